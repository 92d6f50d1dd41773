"""The faster robust-plane kernel against the frozen kernel of main ae9541f (issue 15, item 1).

Same five outputs (the sigmas by the calibrated definition of issue 15, item 2, in both) to 1e-9 (relative, and absolute for values near 0) on random DTMs with and
without outliers and nodata, and on the real DTMs of ../shared/data, at n = 3, 7 and 15, for one
and for two threads.
"""

import numpy as np
import pytest

from landsafe.terrain.characterize import OUTPUTS, characterize_array, window_size
from landsafe.terrain.consensus import ReferencePlanes, TripletTables, consensus_windows, triplet_tables
from landsafe.terrain.robust_plane import kernel_tables
from oracle_robust_plane import robust_filter as oracle_filter


def _oracle(z, p, d_fp, reject=True, k_sigma=1.0):
    n = window_size(d_fp, p)
    h = (n - 1) // 2
    zpad = np.pad(np.asarray(z, float), h, constant_values=np.nan)
    outs = {name: np.empty(z.shape) for name in OUTPUTS}
    oracle_filter(zpad, float(p), n, *kernel_tables(n, p, d_fp), reject, float(k_sigma), *outs.values())
    return outs


def _assert_same(z, p, d_fp, threads=1, reject=True):
    want = _oracle(z, p, d_fp, reject)
    got = characterize_array(z, p, d_fp, reject_outliers=reject, threads=threads)
    for name in OUTPUTS:
        np.testing.assert_allclose(got[name], want[name], rtol=1e-9, atol=1e-9, equal_nan=True, err_msg=name)
    return want


def _random_dtm(shape, seed):
    """Rough terrain with boulder spikes, exactly planar patches and a nodata hole."""
    rng = np.random.default_rng(seed)
    z = np.cumsum(rng.normal(0, 0.2, shape), axis=0) + rng.normal(0, 0.05, shape)
    z[rng.random(shape) < 0.03] += rng.uniform(0.3, 2.0)
    rows, cols = np.mgrid[0:shape[0], 0:shape[1]]
    z[:12, :12] = 0.1 * cols[:12, :12] - 0.05 * rows[:12, :12]     # exactly planar: ties of zero medians
    z[-10:, 20:26] = np.nan
    return z


@pytest.mark.parametrize("n", [3, 7, 15])
@pytest.mark.parametrize("threads", [1, 2])
def test_random_dtm_matches_oracle(n, threads):
    z = _random_dtm((70, 64), seed=n)
    want = _assert_same(z, 2.0, 2.0 * n - 0.5, threads)
    assert np.isfinite(want["slope"]).mean() > 0.4                  # the comparison is not all NaN
    assert (want["n_inliers"][np.isfinite(want["n_inliers"])] < n * n).any()   # outliers were rejected


@pytest.mark.parametrize("n", [5, 7])
def test_float32_prefilter_is_exact_where_float32_is_coarse(n):
    """The consensus rules triplets out on float32 residuals with a margin for their rounding.
    Where that rounding is as large as the noise (a 10^4 m/px ramp with mm noise: float32 steps
    of ~2 mm at the window's edge), the outputs are still the oracle's."""
    rng = np.random.default_rng(n)
    rows, cols = np.mgrid[0:30, 0:30]
    z = 1e4 * (0.7 * cols - 0.4 * rows) + rng.normal(0, 1e-3, (30, 30))
    z[rng.random(z.shape) < 0.05] += 0.05
    _assert_same(z, 2.0, 2.0 * n - 0.5)


def _first_least_median(w, n, inv_p2):
    """LMedS by the plain loop: every triplet's median of the others' squared residuals over its
    norm, the first minimum wins."""
    tri, mats, others, x, y = triplet_tables(n)
    best, plane = np.inf, None
    for t in range(tri.shape[0]):
        gx, gy, b0 = (mats[t, r, 0] * w[tri[t, 0]] + mats[t, r, 1] * w[tri[t, 1]] + mats[t, r, 2] * w[tri[t, 2]]
                      for r in range(3))
        med = np.median((w[others[t]] - (gx * x[others[t]] + gy * y[others[t]] + b0)) ** 2) / (
            1.0 + (gx * gx + gy * gy) * inv_p2)
        if med < best:
            best, plane = med, (gx, gy, b0)
    return (*plane, best)


@pytest.mark.parametrize("n", [3, 5, 7, 9])
@pytest.mark.parametrize("kind", ["noise", "outliers", "ramp 1e4", "beyond float32", "integer ties"])
def test_consensus_windows_is_the_first_least_median(n, kind):
    """consensus_windows (bounds carried from window to window, float32 prefilter, stored squares,
    medians by counts) gives, window by window, the plane and least median of the plain loop, on
    noise, noise with 20 % outliers, a steep ramp (float32 coarse), heights beyond float32's range
    (no prefilter) and integer heights (ties; vertical distances, so the norm is exactly 1)."""
    rng = np.random.default_rng(n)
    n_win, nn = 40, n * n
    W = rng.normal(0, 1, (n_win, nn))
    if kind == "outliers":
        W += (rng.random(W.shape) < 0.2) * rng.uniform(3, 10, W.shape)
    elif kind == "ramp 1e4":
        W = 1e-3 * W + 1e4 * np.tile(np.arange(nn) % n - 0.5 * np.arange(nn) // n, (n_win, 1))
    elif kind == "beyond float32":
        W *= 1e35
    elif kind == "integer ties":
        W = rng.integers(-2, 3, W.shape).astype(float)
    inv_p2 = 0.0 if kind == "integer ties" else 0.25
    # the windows side by side, overlapping by none, as one row of windows n columns apart
    side = np.ascontiguousarray(W.reshape(n_win, n, n).transpose(1, 0, 2).reshape(n, n_win * n))
    tri, mats, others, x, y = triplet_tables(n)
    got = np.empty((4, n_win))
    consensus_windows(side, 0, 0, n, n_win, n, False, True, np.inf, TripletTables(mats, tri, x, y), inv_p2,
                      ReferencePlanes(*got))
    for j in range(n_win):
        assert tuple(got[:, j]) == _first_least_median(W[j], n, inv_p2), (kind, j)


def test_plain_least_squares_matches_oracle():
    _assert_same(_random_dtm((40, 40), seed=1), 2.0, 13.5, reject=False)


@pytest.mark.realdata
@pytest.mark.parametrize("name", ["moon_s85_nac_stereo_1p08m.tif", "earth_vancouver_als_dtm_1m.tif"])
@pytest.mark.parametrize("n", [3, 7, 15])
def test_real_dtm_matches_oracle(shared_data, name, n):
    from landsafe.terrain.dem import read_dem

    d = read_dem(shared_data / name)
    p = d.attrs["pixel_size"]
    z = d.values[:160, :160] if n < 15 else d.values[:90, :90]
    _assert_same(z, p, n * p - 0.01 * p)


@pytest.mark.parametrize("n", [5, 7, 15])
def test_median_of_row_against_numpy(n):
    """The consensus's median by counts is np.median of the other nodes' squared residuals, with
    ties (integer heights: the selection fallback) and without, whatever the known pivots: none,
    one between the two middle values (the search ends at once), just above or far below them,
    the bound and no bound."""
    from landsafe.terrain.consensus import _median_of_row

    mats, tri, others, x, y, *_ = kernel_tables(n, 2.0, 2.0 * n)
    nn = n * n
    npad = -(-nn // 16) * 16
    rank = (nn - 4) // 2 + 3
    rng = np.random.default_rng(n)
    sqs = np.full((tri.shape[0], npad), np.nan)
    sq, small, sqb = np.empty(npad), np.empty(npad), np.empty(2, dtype=np.int64)
    for trial in range(300):
        w = rng.integers(-3, 4, nn) * 0.1 if trial % 3 == 0 else rng.normal(0, 1, nn)   # ties / none
        t = trial % tri.shape[0]
        gx, gy, b0 = mats[t] @ w[tri[t]]
        sqs[t, :nn] = (w - (gx * x + gy * y + b0)) ** 2
        others_sq = sqs[t, others[t]]
        want = np.median(others_sq)
        ordered = np.sort(others_sq)
        mid = 0.5 * (ordered[rank - 3] + ordered[rank - 2])

        def known(p):
            return p, 3 + int(np.sum(others_sq < p))

        pivots = [(-1.0, 0)] + [known(p) for p in (mid if ordered[rank - 3] < ordered[rank - 2] else -1.0,
                                                   ordered[rank - 2] * (1 + 1e-12), 1e-3 * want, ordered[-1])]
        for thr in (np.inf, ordered[min(rank - 2 + trial % 5, nn - 4)] * (1 + 1e-12), 1e-3 * want):
            for p1, c1 in pivots:
                for p2, c2 in pivots[::2]:
                    got = _median_of_row(sqs, sqs.view(np.int64), t, tri, nn, thr, p1, c1, p2, c2, sq, sqb, small)
                    assert got == want, (trial, thr, p1, p2)