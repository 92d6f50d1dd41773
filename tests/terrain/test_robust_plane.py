"""Deterministic-consensus robust plane, slope, roughness and sigmas (thesis 7.2, eq. 7.1-7.13)."""

import math

import numpy as np
import pytest

from landsafe.terrain.characterize import characterize_array
from landsafe.terrain.consensus import outlier_free_probability, triplets
from landsafe.terrain.robust_plane import fit_window

WINDOWS = [3, 5, 7, 9, 11]


def _grid(n, p):
    h = (n - 1) // 2
    off = np.arange(-h, h + 1) * p
    return off[None, :], -off[:, None]          # x east (columns), y north (rows go south)


def test_triplets_3x3_are_the_12_symmetric_ones():
    tri = triplets(3)
    assert tri.shape == (12, 3)
    assert len({tuple(sorted(t)) for t in tri}) == 12
    assert 4 not in tri                           # never the centre node
    for t in tri:                                 # all proper triangles (not collinear)
        r, c = np.divmod(t, 3)
        assert abs(np.linalg.det(np.column_stack([r, c, np.ones(3)]))) > 0
    # closed under the 8 symmetries of the square
    sets = {tuple(sorted(t)) for t in tri}
    for f in (lambda r, c: (c, r), lambda r, c: (r, 2 - c), lambda r, c: (2 - r, c)):
        mapped = {tuple(sorted(3 * f(*divmod(k, 3))[0] + f(*divmod(k, 3))[1] for k in t)) for t in sets}
        assert mapped == sets


def test_triplet_count_bounded_for_large_windows():
    assert triplets(5).shape == (24, 3) and triplets(21).shape == (24, 3)
    assert triplets(21).max() < 21 * 21


def test_eq_7_1_worked_example():
    # 7.2: n^2 = 9, worst case eps = (n^2 - 1) / 2 n^2 = 0.44 -> P = 89.5 %
    assert outlier_free_probability(8 / 18, 12) == pytest.approx(0.895, abs=5e-4)


@pytest.mark.parametrize("n", WINDOWS)
def test_flat_plane_gives_exact_zeros(n):
    f = fit_window(np.full((n, n), -1088.173), 2.0)
    assert (f.slope, f.slope_sigma, f.roughness, f.roughness_sigma) == (0.0, 0.0, 0.0, 0.0)
    assert f.n_inliers == n * n


@pytest.mark.parametrize("n", WINDOWS)
def test_tilted_plane_exact_slope_every_window(n):
    x, y = _grid(n, 1.5)
    for gx, gy in [(0.1, -0.2), (0.0, 0.57735), (-1.2, 0.3)]:
        f = fit_window(gx * x + gy * y + 312.25, 1.5)
        assert f.slope == pytest.approx(math.atan(math.hypot(gx, gy)), rel=1e-12)
        assert abs(f.roughness) < 1e-9 and f.slope_sigma < 1e-9


def test_slope_invariant_to_constant_offset():
    rng = np.random.default_rng(5)
    z = np.cumsum(rng.normal(size=(40, 40)), axis=1) * 0.3
    a = characterize_array(z, 2.0, 9.0)
    b = characterize_array(z + 1737.4e3, 2.0, 9.0)
    for name in a:
        assert np.allclose(a[name], b[name], rtol=1e-7, atol=1e-8, equal_nan=True), name


def test_n3_noise_free_equals_independent_least_squares():
    rng = np.random.default_rng(11)
    x, y = _grid(3, 2.0)
    design = np.column_stack([np.broadcast_to(x, (3, 3)).ravel(), np.broadcast_to(y, (3, 3)).ravel(), np.ones(9)])
    for _ in range(20):
        gx, gy, b = rng.normal(0, 0.3), rng.normal(0, 0.3), rng.normal(0, 50)
        z = gx * x + gy * y + b                     # noise-free, no outliers: robust = plain fit
        k, *_ = np.linalg.lstsq(design, z.ravel(), rcond=None)
        assert fit_window(z, 2.0, 5.6).slope == pytest.approx(math.atan(math.hypot(k[0], k[1])), rel=1e-12)
    # and without outlier detection on arbitrary data, every output against numpy (eq. 7.4-7.13)
    for _ in range(20):
        z = rng.normal(0, 1.0, (3, 3))
        f = fit_window(z, 2.0, 5.6, reject_outliers=False)
        k, rss, *_ = np.linalg.lstsq(design, z.ravel(), rcond=None)
        s = math.atan(math.hypot(k[0], k[1]))
        s2 = rss[0] / (9 - 3)
        cov = s2 * np.linalg.inv(design.T @ design)
        u = k[:2] / np.hypot(k[0], k[1])
        assert f.slope == pytest.approx(s, rel=1e-10)
        assert f.slope_sigma == pytest.approx(math.sqrt(u @ cov[:2, :2] @ u) * math.cos(s) ** 2, rel=1e-9)
        foot = np.hypot(design[:, 0], design[:, 1]) <= 2.8   # {m}: nodes inside d_FP / 2
        res = z.ravel() - design @ k
        p = np.flatnonzero(foot)[np.argmax(np.abs(res[foot]))]
        assert f.roughness == pytest.approx(res[p], rel=1e-9)
        xp = design[p] / np.array([2.0, 2.0, 1.0])            # (x, y, 1) in pixels, as X
        xpx = design / np.array([2.0, 2.0, 1.0])
        q = xp @ np.linalg.inv(xpx.T @ xpx) @ xp
        assert f.roughness_sigma == pytest.approx(math.sqrt((1 + q) * s2), rel=1e-9)


def test_2d_case_of_7_3_outlier_rejected_vs_biased():
    """Table 7-1 in spirit: 5 nodes 2 m apart, 5 deg slope, noise ~0.08 m, a 0.56 m "boulder" at
    x = +2 m. The profile is extruded across a 5 x 5 window (the 2-D case of the 3-D filter).

    Table 7-1: w/o detection 7.0 deg / 0.42 m / 0.26 m, with it 5.3 deg / 0.60 m / 0.12 m.
    """
    xs = np.arange(-2, 3) * 2.0
    noise = np.array([0.05, -0.08, 0.1, -0.03, -0.06])
    profile = math.tan(math.radians(5.0)) * xs + noise
    profile[3] += 0.56
    z = np.tile(profile, (5, 1))
    robust = fit_window(z, 2.0, 10.0)
    plain = fit_window(z, 2.0, 10.0, reject_outliers=False)
    assert robust.n_inliers == 20                   # exactly the boulder column rejected
    assert math.degrees(robust.slope) == pytest.approx(5.0, abs=0.6)
    assert robust.roughness == pytest.approx(0.56, abs=0.05)
    assert robust.roughness_sigma == pytest.approx(0.1, abs=0.03)
    assert math.degrees(plain.slope) > math.degrees(robust.slope) + 1.0   # over-estimated
    assert plain.roughness < 0.45                                         # under-estimated
    assert plain.roughness_sigma > 2.0 * robust.roughness_sigma           # inflated


def _monte_carlo(n, k_sigma, boulder, seed, grid=34, noise=0.05, slope_deg=10.0, p=2.0, reject=True, height=0.8):
    rng = np.random.default_rng(seed)
    h = (n - 1) // 2
    size = grid * n                                 # independent windows side by side
    rows, cols = np.mgrid[0:size, 0:size] * p
    g = math.tan(math.radians(slope_deg))
    z = g * (math.cos(0.3) * cols + math.sin(0.3) * rows) + rng.normal(0, noise, (size, size))
    ci = np.arange(grid) * n + h
    if boulder:
        z[np.ix_(ci, ci + 1)] += height
    out = characterize_array(z, p, n * p - 0.5, reject, k_sigma)
    sel = np.ix_(ci, ci)
    return {k: v[sel] for k, v in out.items()}


@pytest.mark.parametrize("boulder", [False, True], ids=["noise", "boulder"])
@pytest.mark.parametrize("n", [3, 5, 7])
def test_sigmas_match_monte_carlo_scatter(n, boulder):
    """SPEC-INDEX 7.2 outlier rule: with the thesis's 1 sigma_w inliers, sigma_S (eq. 7.8) and
    sigma_R (eq. 7.13) predict the empirical scatter of S and R within 0.85-1.15, on a noisy plane
    and on one with a boulder node in every footprint (the table of docs/terrain.md)."""
    o = _monte_carlo(n, 1.0, boulder, seed=3 + n + (10 if boulder else 0))
    assert np.sqrt(np.mean(o["slope_sigma"] ** 2)) / o["slope"].std() == pytest.approx(1.0, abs=0.15)
    assert np.sqrt(np.mean(o["roughness_sigma"] ** 2)) / o["roughness"].std() == pytest.approx(1.0, abs=0.15)
    assert o["n_inliers"].mean() < n * n - (0.5 if boulder else 0.2 * n * n)   # the 1 sigma_w rule is in force
    if boulder:
        assert o["roughness"].mean() == pytest.approx(0.8, abs=0.01)


@pytest.mark.parametrize("height", [0.15, 0.25, 0.4])
def test_sigmas_conservative_between_the_two_regimes(height):
    """A boulder node of 3-8 noise sigmas (between noise only and the 16-sigma boulder): the
    sigmas may over-state the scatter (docs/terrain.md, limits) but never under-state it."""
    o = _monte_carlo(5, 1.0, True, seed=18, height=height)
    assert np.sqrt(np.mean(o["slope_sigma"] ** 2)) / o["slope"].std() > 0.9
    assert np.sqrt(np.mean(o["roughness_sigma"] ** 2)) / o["roughness"].std() > 0.9


def test_thesis_sigma_under_estimates_on_noise_the_calibrated_does_not():
    """On a noisy plane eq. 7.6 on the truncated inliers with eq. 7.5 gives about 1/3 of the slope
    scatter (docs/terrain.md); without outlier detection (plain least squares) eq. 7.5 is exact."""
    o = _monte_carlo(5, 1.0, False, seed=1)
    plain = _monte_carlo(5, 1.0, False, seed=1, reject=False)
    assert np.sqrt(np.mean(plain["slope_sigma"] ** 2)) / plain["slope"].std() == pytest.approx(1.0, abs=0.1)
    # the robust fit scatters more than plain least squares, and its sigma says so
    assert o["slope"].std() > 1.5 * plain["slope"].std()
    assert np.mean(o["slope_sigma"] ** 2) > 2.0 * np.mean(plain["slope_sigma"] ** 2)


def test_sigmas_scale_with_the_noise_and_ignore_an_added_plane():
    """Equivariance (plane_sigma): heights a z + b give sigma_g (eq. 7.8: sigma_S / cos^2 S) and
    sigma_R a times those of z, and an added
    plane leaves sigma_R alone (sigma_S follows the fall line, which the plane turns), wherever the
    consensus picks the same triplet (the normal-distance weighting can change it: here rarely)."""
    rng = np.random.default_rng(8)
    z = rng.normal(0, 0.05, (40, 40))
    z[rng.random(z.shape) < 0.03] += 0.6                          # boulder nodes
    rows, cols = np.mgrid[0:40, 0:40] * 2.0
    a = characterize_array(z, 2.0, 9.5)
    ok = np.isfinite(a["slope"])
    for b, scale, names in [(characterize_array(3.0 * z + 17.0, 2.0, 9.5), 3.0, ("slope_sigma", "roughness_sigma")),
                            (characterize_array(z + 1e-3 * cols - 2e-3 * rows, 2.0, 9.5), 1.0, ("roughness_sigma",))]:
        same = ok & np.isclose(b["roughness"], scale * a["roughness"], rtol=1e-9, atol=1e-12)
        same &= b["n_inliers"] == a["n_inliers"]
        assert same.sum() > 0.9 * ok.sum()
        for name in names:
            # sigma_g = sigma_S / cos^2 S (eq. 7.8) is the equivariant one
            unit_a, unit_b = ((np.cos(o["slope"]) ** -2 if name == "slope_sigma" else 1.0) for o in (a, b))
            np.testing.assert_allclose((b[name] * unit_b)[same], scale * (a[name] * unit_a)[same], rtol=1e-6,
                                       err_msg=name)


def test_window_touching_nodata_is_nodata():
    z = np.zeros((9, 9))
    z[4, 4] = np.nan
    out = characterize_array(z, 2.0, 5.6)
    expect = np.zeros((9, 9), bool)
    expect[3:6, 3:6] = True
    expect[0, :] = expect[-1, :] = expect[:, 0] = expect[:, -1] = True     # windows leaving the raster
    for name, v in out.items():
        assert np.array_equal(np.isnan(v), expect), name


def test_median6_against_numpy():
    from landsafe.terrain.consensus import _median6_values

    rng = np.random.default_rng(4)
    for _ in range(300):
        v = rng.integers(0, 5, 6).astype(float) if rng.random() < 0.3 else rng.random(6)  # with ties
        assert _median6_values(*v) == np.median(v)
