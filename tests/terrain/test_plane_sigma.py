"""Calibrated sigmas of the robust plane (plane_sigma, sigma_calibration; issue 15, item 2)."""

import math

import numpy as np
import pytest

from landsafe.terrain.plane_sigma import (C_GRID, calibrated_sigmas, calibrated_sigmas_rows, noise_variance,
                                         noise_variance_rows)
from landsafe.terrain.consensus import footprint_mask, triplet_tables
from landsafe.terrain.robust_plane import kernel_tables, robust_filter
from landsafe.terrain.sigma_calibration import _table, forced_threshold_fits, unit_noise_table


@pytest.mark.parametrize("n", [3, 5, 7])
def test_calibration_runs_the_production_estimator(n):
    """forced_threshold_fits with the thesis's rule gives robust_filter's slope, R and eta."""
    p, d_fp = 2.0, 2.0 * n - 0.5
    mats, tri, others, x, y, foot, cal = kernel_tables(n, p, d_fp)
    rng = np.random.default_rng(n)
    windows = rng.normal(0, 0.05, (300, n, n))
    windows[::3, n // 2, n // 2 + 1] += 0.8                     # some with a boulder node
    out, dev = np.empty((300, 8)), np.empty((300, n * n))
    w = (windows - windows[:, n // 2, n // 2][:, None, None]).reshape(300, -1)
    forced_threshold_fits(w, -1.0, mats, tri, others, x, y, foot, 1.0 / p ** 2, out, dev)
    for t in range(300):
        outs = [np.empty((1, 1)) for _ in range(5)]
        robust_filter(windows[t], p, n, mats, tri, others, x, y, foot, cal, True, 1.0, 1.0, *outs)
        assert outs[0][0, 0] == pytest.approx(math.atan(math.hypot(out[t, 0], out[t, 1]) / p), rel=1e-9, abs=1e-12)
        assert outs[2][0, 0] == pytest.approx(out[t, 4], rel=1e-9, abs=1e-12)
        assert outs[4][0, 0] == out[t, 5]


@pytest.mark.parametrize("n", [3, 7])
def test_no_truncation_reproduces_least_squares_theory(n):
    """At c = inf (plain least squares) the Monte Carlo gives eq. 7.5's covariance (f = 1) and, for
    a footprint of the centre node alone, E[R^2] = 1 - leverage of the centre = 1 - 1/n^2."""
    tri, mats, others, x, y = triplet_tables(n)
    centre = np.zeros(n * n, bool)
    centre[n * n // 2] = True
    w = np.random.default_rng(1).normal(size=(20000, n * n))
    out, dev = np.empty((20000, 8)), np.empty((20000, n * n))
    forced_threshold_fits(w, math.inf, mats, tri, others, x, y, centre, 0.0, out, dev)
    assert 0.5 * np.mean(out[:, 0] ** 2 + out[:, 1] ** 2) / out[:, 3].mean() == pytest.approx(1.0, abs=0.03)
    assert np.mean(out[:, 4] ** 2) == pytest.approx(1.0 - 1.0 / n ** 2, rel=0.03)
    assert unit_noise_table(n, centre)[1, -1] == pytest.approx(1.0 - 1.0 / n ** 2, rel=0.05)


@pytest.mark.parametrize("n", [3, 5, 7])
def test_tables_fade_to_no_truncation(n):
    """Far thresholds truncate nothing: f(8) -> 1, V0(8) -> V0(inf); heavy truncation pulls the
    refit (f(1) > 1.4) and a maximum of noise is larger than one node's error (V0 > 2)."""
    cal = unit_noise_table(n, footprint_mask(n, 1.0, n - 0.25))
    assert cal[0, -2] == pytest.approx(1.0, abs=0.03) and cal[0, -1] == 1.0
    assert cal[1, -2] == pytest.approx(cal[1, -1], rel=0.03)
    assert cal[0, list(C_GRID).index(1.0)] > 1.4
    assert (cal[1, :-1] > 2.0).all() and (np.diff(cal[2, :-1]) <= 0.05).all()
    g, n_out, tau0, tau1 = cal[3, :4]
    assert 2.0 < g < 4.0 and n_out == min(n * n // 4, 12) and 0.8 < tau0 < 1.3 and 0.8 < tau1 < 1.3


def test_tables_are_deterministic_and_checked():
    foot = footprint_mask(5, 2.0, 9.5)
    first = unit_noise_table(5, foot).copy()
    _table.cache_clear()
    assert np.array_equal(unit_noise_table(5, foot), first)
    with pytest.raises(ValueError, match="footprint mask has 9 nodes"):
        unit_noise_table(5, np.ones(9, bool))


def _noise_variance(e, cal):
    return noise_variance(e, e.mean(), float(np.sum((e - e.mean()) ** 2)), cal, np.empty(9))


def test_calibrated_sigmas_limits():
    cal = unit_noise_table(3, footprint_mask(3, 2.0, 5.6))
    assert _noise_variance(np.zeros(9), cal) == 0.0                                  # exactly planar
    e = np.array([0.0, 0.1, -0.1, 0.05, 0.0, -0.05, 0.02, 0.0, -0.02])
    sig2 = _noise_variance(e, cal)
    assert sig2 == pytest.approx(np.var(e) / cal[3, 2])               # no node beyond G sigma_w
    var_g, var_r = calibrated_sigmas(sig2, math.inf, 0.25, 0.4, 0.5, cal)
    assert var_g == pytest.approx(0.25 * sig2)                         # c = inf: eq. 7.5 (f = 1)
    assert var_r == pytest.approx(1.4 * sig2)                          # |R| = 0.5 >> noise: eq. 7.13
    assert calibrated_sigmas(sig2, math.inf, 0.25, 0.4, 0.01, cal)[1] == pytest.approx(cal[1, -1] * sig2)
    one = e.copy()
    one[1] = 5.0                                                       # a feature node: left out
    assert _noise_variance(one, cal) == pytest.approx(np.var(np.delete(one, 1)) / cal[3, 3])
    two = e.copy()
    two[[1, 2]] = 5.0                                                  # two equal ones: not masked
    assert _noise_variance(two, cal) == pytest.approx(np.var(np.delete(two, [1, 2])) / cal[3, 4])


def _windows_for_noise_test(n, rng):
    """Deviations (n^2 x windows): Gaussian noise with feature nodes; few candidates (nodes at
    +-1 with at most three features, the candidate list of the branch-free pass); equal |e - mean|
    of opposite sign (mean exactly 0: the order of ties decides which e is left out first); an
    exactly planar window; a nodata window."""
    nn = n * n
    gauss = rng.normal(size=(nn, 30))
    gauss[rng.random(gauss.shape) < 0.05] += rng.uniform(3.0, 8.0)
    few = np.where(np.arange(nn)[:, None] % 2 == 0, 1.0, -1.0) * np.ones((nn, 30))
    for j in range(30):
        few[rng.choice(nn, j % 4, replace=False), j] = rng.choice([-6.0, 6.0, 9.0], j % 4)
    # a pair of equal |e - mean| of opposite sign (e = c +- 6 about the mean c = 0.5 given to both;
    # c +- 6 exact), among noise; in the second window the pair comes in the other node order
    tie = rng.normal(0.5, 0.3, nn)
    tie[[1, nn - 2]] = 6.5, -5.5
    ties = np.stack([tie, tie[::-1], np.zeros(nn), np.full(nn, np.nan)], axis=1)   # planar, nodata
    return np.ascontiguousarray(np.hstack([gauss, few, ties]))


@pytest.mark.parametrize("n", [3, 5, 7, 15])
def test_noise_variance_rows_is_the_per_window_value(n):
    """The chunked noise sigma is bitwise that of noise_variance, window by window, on both of its
    paths (list filled from all nodes, from gathered candidates) and across chunk splits."""
    cal = kernel_tables(n, 2.0, 2.0 * n - 0.5)[-1]
    e = _windows_for_noise_test(n, np.random.default_rng(n))
    nn, m = e.shape
    j_max = int(cal[3, 1])
    mean = e.sum(axis=0) / nn
    mean[-4:-2] = 0.5
    ss = ((e - mean) ** 2).sum(axis=0)
    want = np.array([noise_variance(np.ascontiguousarray(e[:, j]), mean[j], ss[j], cal, np.empty(2 * j_max))
                     for j in range(m)])
    assert (want[:-4] != ss[:-4] / nn / cal[3, 2]).any()           # some features were left out
    assert want[-2] == want[-1] == 0.0                               # planar; nodata (no scatter known)
    for lo, hi in [(0, m), (30, 60), (60, m)]:
        got = np.empty(hi - lo)
        noise_variance_rows(np.ascontiguousarray(e[:, lo:hi]), mean[lo:hi].copy(), ss[lo:hi].copy(), cal,
                            np.empty((j_max, hi - lo)), np.empty((j_max, hi - lo)), np.empty((8, hi - lo)),
                            np.empty((nn, hi - lo)), got, hi - lo)
        np.testing.assert_array_equal(got, want[lo:hi])


def test_calibrated_sigmas_rows_is_the_per_window_value():
    """The chunked sigmas are bitwise calibrated_sigmas, window by window: c on grid points,
    between them, below and above the grid, no threshold (inf), no noise (sig2 = 0), |R| either
    side of Q(c) sigma."""
    cal = unit_noise_table(3, footprint_mask(3, 2.0, 5.6))
    rng = np.random.default_rng(7)
    m = 200
    sig2 = rng.uniform(0.5, 2.0, m)
    c = np.concatenate([C_GRID[:-1], rng.uniform(0.0, 10.0, m - C_GRID.size - 2), [0.1, 50.0, 1.0]])
    thr = c * np.sqrt(sig2)
    thr[::7] = math.inf
    sig2[::11] = 0.0
    qg, quad = rng.uniform(0.05, 0.5, m), rng.uniform(0.1, 1.0, m)
    r_abs = rng.uniform(0.0, 4.0, m) * np.sqrt(sig2)
    want = np.array([calibrated_sigmas(sig2[j], thr[j], qg[j], quad[j], r_abs[j], cal) for j in range(m)])
    var_g, var_r = np.empty(m), np.empty(m)
    calibrated_sigmas_rows(sig2, thr, qg, quad, r_abs, cal, np.empty(m), np.empty(m), var_g, var_r, m)
    np.testing.assert_array_equal(var_g, want[:, 0])
    np.testing.assert_array_equal(var_r, want[:, 1])
    assert len({round(v / s, 9) for v, s in zip(want[:, 1], sig2) if s > 0}) > 100    # many table values met
