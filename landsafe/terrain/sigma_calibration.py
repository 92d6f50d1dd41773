"""Unit-noise Monte Carlo tables of :mod:`landsafe.terrain.plane_sigma` (f, m, V0, Q over c).

For one window geometry (n, footprint nodes {m}) and each truncation point c of
:data:`~landsafe.terrain.plane_sigma.C_GRID`: ``N_WINDOWS`` windows of independent N(0, 1)
heights (a level plane: equivariance makes any plane and any sigma the same case) go through the
estimator of :func:`~landsafe.terrain.robust_plane.robust_filter` with the inlier threshold fixed
at c (the thesis: k sigma_w), and give

* m(c) = mean s^2 of eq. 7.6;
* f(c) = mean |g_hat|^2 / mean trace (X^T X)^-1 of the gradient (isotropic at a level plane:
  the ratio of the gradient's true covariance to the one eq. 7.5 predicts with the true sigma);
* V0(c) = mean R^2 and Q(c) = the (1 - ALPHA) quantile of |R| (R of eq. 7.9-7.11).

Seeded (``SEED``, the same windows for every c), so the tables, and with them every sigma, are deterministic;
``python -m landsafe.terrain.sigma_calibration 7 3.375`` prints one (n, footprint radius in
pixels). The tables are computed once per geometry and process (about 0.05 s at n = 3, 0.5 s
at n = 15).
"""

from __future__ import annotations

import functools
import math
import sys

import numba
import numpy as np

from landsafe.terrain.plane_sigma import ALPHA, C_GRID, ROWS
from landsafe.terrain.robust_plane import _consensus, _least_squares, _triplet_tables

__all__ = ["unit_noise_table", "forced_threshold_fits", "N_WINDOWS", "SEED"]

N_WINDOWS = 6000
SEED = 20261215


@numba.njit(cache=True, nogil=True, error_model="numpy")
def forced_threshold_fits(W, thr, mats, tri, others, x, y, foot, inv_p2, out):
    """The estimator of ``robust_filter`` on each row of ``W`` (n^2 heights) with the inlier
    threshold ``thr`` (> 0: fixed; < 0: -thr times sigma_w, the thesis's rule; inf: all nodes).

    Writes out[t] = (g_x, g_y, s^2 of eq. 7.6, trace (X^T X)^-1 of the gradient / 2, R, eta),
    gradients in height units per pixel.
    """
    nn = W.shape[1]
    k_lo = (nn - 4) // 2
    buf, small, e = np.empty(nn), np.empty(nn), np.empty(nn)
    planes = np.empty((tri.shape[0], 4))
    alive = np.empty(tri.shape[0], dtype=np.bool_)
    use = np.empty(nn, dtype=np.bool_)
    inv = np.empty((3, 3))
    for t in range(W.shape[0]):
        w = W[t]
        bgx, bgy, bb, _ = _consensus(w, x, y, mats, tri, others, inv_p2, k_lo, buf, small, planes, alive, math.inf)
        mean = 0.0
        for k in range(nn):
            e[k] = w[k] - (bgx * x[k] + bgy * y[k] + bb)
            mean += e[k]
        mean /= nn
        var = 0.0
        for k in range(nn):
            var += (e[k] - mean) ** 2
        lim = thr if thr > 0 else -thr * math.sqrt(var / nn)
        eta = 0
        for k in range(nn):
            use[k] = abs(e[k]) <= lim
            eta += use[k]
        gx = math.nan
        if eta > 3:
            gx, gy, b0 = _least_squares(w, x, y, use, inv)
        if not math.isfinite(gx):
            for k in range(nn):
                use[k] = True
            eta = nn
            gx, gy, b0 = _least_squares(w, x, y, use, inv)
        rss = 0.0
        pbest, rbest = -1.0, 0.0
        for k in range(nn):
            r = w[k] - (gx * x[k] + gy * y[k] + b0)
            rss += r * r * (1.0 if use[k] else 0.0)
            if foot[k] and abs(r) > pbest:
                pbest, rbest = abs(r), r
        out[t, 0], out[t, 1], out[t, 2] = gx, gy, rss / (eta - 3)
        out[t, 3], out[t, 4], out[t, 5] = 0.5 * (inv[0, 0] + inv[1, 1]), rbest, eta


@functools.lru_cache(maxsize=64)
def _table(n: int, foot_bytes: bytes) -> np.ndarray:
    tri, mats, others, x, y = _triplet_tables(n)
    foot = np.frombuffer(foot_bytes, dtype=np.bool_).copy()
    cal = np.empty((len(ROWS), C_GRID.size))
    out = np.empty((N_WINDOWS, 6))
    # the same windows for every c (common random numbers): the tables are smooth in c
    W = np.random.default_rng(SEED).normal(size=(N_WINDOWS, n * n))
    for col, c in enumerate(C_GRID):
        forced_threshold_fits(W, c, mats, tri, others, x, y, foot, 0.0, out)
        if math.isinf(c):
            m, f = 1.0, 1.0       # plain least squares on all nodes: eq. 7.5 and 7.6 are exact
        else:
            m = out[:, 2].mean()
            f = 0.5 * np.mean(out[:, 0] ** 2 + out[:, 1] ** 2) / out[:, 3].mean()
        cal[:, col] = (m / c ** 2, m, f, np.mean(out[:, 4] ** 2), np.quantile(np.abs(out[:, 4]), 1.0 - ALPHA))
    cal.setflags(write=False)
    return cal


def unit_noise_table(n: int, foot: np.ndarray) -> np.ndarray:
    """The table ``cal`` of :func:`~landsafe.terrain.plane_sigma.calibrated_sigmas` for window size n
    and footprint mask ``foot`` (n^2 booleans), rows :data:`~landsafe.terrain.plane_sigma.ROWS`."""
    foot = np.ascontiguousarray(foot, dtype=np.bool_)
    if foot.size != n * n:
        raise ValueError(f"footprint mask has {foot.size} nodes, the {n} x {n} window {n * n}")
    return _table(int(n), foot.tobytes())


if __name__ == "__main__":
    from landsafe.terrain.robust_plane import footprint_mask

    n_arg, radius = int(sys.argv[1]), float(sys.argv[2])
    table = unit_noise_table(n_arg, footprint_mask(n_arg, 1.0, 2.0 * radius))
    print("c     " + " ".join(f"{c:7.2f}" for c in C_GRID))
    for name, row in zip(ROWS, table):
        print(f"{name:5s} " + " ".join(f"{v:7.3f}" for v in row))
