"""The faster robust-plane kernel against the frozen kernel of main ae9541f (issue 15, item 1).

Same five outputs (the sigmas by the calibrated definition of issue 15, item 2, in both) to 1e-9 (relative, and absolute for values near 0) on random DTMs with and
without outliers and nodata, and on the real DTMs of ../shared/data, at n = 3, 7 and 15, for one
and for two threads.
"""

import numpy as np
import pytest

from landsafe.terrain.characterize import OUTPUTS, characterize_array, window_size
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
def test_median_by_counts_against_numpy(n):
    """The median by counts is np.median of the other nodes' squared residuals, with ties (integer
    heights: the selection fallback) and without, whatever the first pivot (none, just above the
    lower middle value, far below it)."""
    from landsafe.terrain.robust_plane import _median_by_counts

    mats, tri, others, x, y, *_ = kernel_tables(n, 2.0, 2.0 * n)
    nn = n * n
    k_lo = (nn - 4) // 2
    rng = np.random.default_rng(n)
    buf, small = np.empty(nn), np.empty(nn)
    for trial in range(300):
        w = rng.integers(-3, 4, nn) * 0.1 if trial % 3 == 0 else rng.normal(0, 1, nn)   # ties / none
        t = trial % tri.shape[0]
        gx, gy, b0 = mats[t] @ w[tri[t]]
        sq = (w[others[t]] - (gx * x[others[t]] + gy * y[others[t]] + b0)) ** 2
        want = np.median(sq)
        for thr in (np.inf, np.sort(sq)[k_lo + 1 + trial % 5] * (1 + 1e-12), 1e-3 * want):
            assert _median_by_counts(w, x, y, tri, t, gx, gy, b0, thr, k_lo, buf, small) == want
