"""Unit-noise Monte Carlo tables of :mod:`landsafe.terrain.plane_sigma` (f, V0, Q over c; G, tau0, tau1).

For one window geometry (n, footprint nodes {m}): ``N_WINDOWS`` windows of independent N(0, 1)
heights (a level plane: by equivariance any plane and any sigma is the same case) go through
the estimator of :func:`~landsafe.terrain.robust_plane.robust_filter` (:func:`forced_threshold_fits`,
vertical distances) with the inlier threshold fixed at each c of
:data:`~landsafe.terrain.plane_sigma.C_GRID` (the same windows for every c, so the tables are
smooth in c), and give

* f(c) = mean |g_hat|^2 / mean trace (X^T X)^-1 of the gradient: at a level plane the covariance
  is isotropic, so this is the ratio of the gradient's covariance to eq. 7.5's with the true sigma;
* V0(c) = mean R^2 and Q(c) = the (1 - ALPHA) quantile of |R| (R of eq. 7.9-7.11);
* G = the (1 - ALPHA) quantile of max |e_i - mean e| / sigma_w (e: deviations from the LMedS
  reference plane; it does not depend on the threshold), tau_0^2 = the mean sigma_w^2 of the
  windows below G, tau_j^2 (j = 1..J) = the mean variance of the other nodes when j nodes of
  the window, at random distinct places, are raised by ``FAR`` sigma.

Seeded (``SEED``), so the tables, and with them every sigma, are deterministic. They are computed
once per geometry and process (0.5 / 1 / 2.7 s CPU at n = 3 / 7 / 15); print one with
``python -m landsafe.terrain.sigma_calibration N RADIUS`` (window size, footprint radius in
pixels), e.g. ``7 3.375``.
"""

from __future__ import annotations

import functools
import math
import sys

import numba
import numpy as np

from landsafe.terrain.consensus import ReferencePlanes, TripletTables, consensus_windows, footprint_mask, triplet_tables
from landsafe.terrain.least_squares import least_squares
from landsafe.terrain.plane_sigma import ALPHA, C_GRID

__all__ = ["unit_noise_table", "forced_threshold_fits", "removable", "N_WINDOWS", "SEED", "FAR"]

N_WINDOWS = 6000
SEED = 20261215
FAR = 1000.0    # sigma: nodes this far out are always the ones the outlier test leaves out


def removable(n: int) -> int:
    """J of :mod:`~landsafe.terrain.plane_sigma`: at most this many feature nodes are left out."""
    return min(n * n // 4, 12)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def forced_threshold_fits(W, thr, mats, tri, others, x, y, foot, inv_p2, out, dev):
    """The estimator of ``robust_filter`` on each row of ``W`` (n^2 heights) with the inlier
    threshold ``thr`` (> 0: fixed; < 0: -thr times sigma_w, the thesis's rule; inf: all nodes).

    Writes out[t] = (g_x, g_y, s^2 of eq. 7.6, trace (X^T X)^-1 of the gradient / 2, R, eta,
    max |e_i - mean e| / sigma_w, sigma_w^2), gradients in height units per pixel; dev[t] = e.
    """
    n_win, nn = W.shape
    n = int(round(math.sqrt(nn)))
    e = np.empty(nn)
    use = np.empty(nn, dtype=np.bool_)
    inv = np.empty((3, 3))
    # the windows side by side, n columns apart, as consensus_windows reads them; each on its own
    side = np.empty((n, n * n_win))
    for t in range(n_win):
        for a in range(n):
            for c in range(n):
                side[a, t * n + c] = W[t, a * n + c]
    ref = np.empty((4, n_win))
    consensus_windows(side, 0, 0, n, n_win, n, False, False, math.inf, TripletTables(mats, tri, x, y), inv_p2,
                      ReferencePlanes(ref[0], ref[1], ref[2], ref[3]))
    for t in range(n_win):
        w = W[t]
        bgx, bgy, bb = ref[0, t], ref[1, t], ref[2, t]
        mean = 0.0
        for k in range(nn):
            e[k] = w[k] - (bgx * x[k] + bgy * y[k] + bb)
            mean += e[k]
        mean /= nn
        ss = 0.0
        big = 0.0
        for k in range(nn):
            ss += (e[k] - mean) ** 2
            big = max(big, abs(e[k] - mean))
        lim = thr if thr > 0 else -thr * math.sqrt(ss / nn)
        eta = 0
        for k in range(nn):
            use[k] = abs(e[k]) <= lim
            eta += use[k]
        gx = math.nan
        if eta > 3:
            gx, gy, b0 = least_squares(w, x, y, use, inv)
        if not math.isfinite(gx):
            for k in range(nn):
                use[k] = True
            eta = nn
            gx, gy, b0 = least_squares(w, x, y, use, inv)
        rss = 0.0
        pbest, rbest = -1.0, 0.0
        for k in range(nn):
            r = w[k] - (gx * x[k] + gy * y[k] + b0)
            rss += r * r * (1.0 if use[k] else 0.0)
            if foot[k] and abs(r) > pbest:
                pbest, rbest = abs(r), r
        out[t, 0], out[t, 1], out[t, 2] = gx, gy, rss / (eta - 3)
        out[t, 3], out[t, 4], out[t, 5] = 0.5 * (inv[0, 0] + inv[1, 1]), rbest, eta
        out[t, 6], out[t, 7] = big / math.sqrt(ss / nn), ss / nn
        dev[t] = e


@functools.lru_cache(maxsize=64)
def _table(n: int, foot_bytes: bytes) -> np.ndarray:
    tri, mats, others, x, y = triplet_tables(n)
    foot = np.frombuffer(foot_bytes, dtype=np.bool_).copy()
    nn = n * n
    n_out = removable(n)
    cal = np.zeros((4, C_GRID.size))       # n_out + 3 <= C_GRID.size holds the last row
    out, dev = np.empty((N_WINDOWS, 8)), np.empty((N_WINDOWS, nn))
    rng = np.random.default_rng(SEED)
    W = rng.normal(size=(N_WINDOWS, nn))
    for col, c in enumerate(C_GRID):
        forced_threshold_fits(W, c, mats, tri, others, x, y, foot, 0.0, out, dev)
        # plain least squares on all nodes (c = inf): eq. 7.5 is exact, f = 1
        f = 1.0 if math.isinf(c) else 0.5 * np.mean(out[:, 0] ** 2 + out[:, 1] ** 2) / out[:, 3].mean()
        cal[:3, col] = f, np.mean(out[:, 4] ** 2), np.quantile(np.abs(out[:, 4]), 1.0 - ALPHA)
    g = np.quantile(out[:, 6], 1.0 - ALPHA)
    cal[3, :3] = g, n_out, out[out[:, 6] <= g, 7].mean()
    places = np.argsort(rng.random((N_WINDOWS, nn)), axis=1)
    for j in range(1, n_out + 1):
        far = np.zeros((N_WINDOWS, nn), bool)
        np.put_along_axis(far, places[:, :j], True, axis=1)
        forced_threshold_fits(W + FAR * far, math.inf, mats, tri, others, x, y, foot, 0.0, out, dev)
        cal[3, 2 + j] = np.ma.masked_array(dev, far).var(axis=1).mean()
    cal.setflags(write=False)
    return cal


def unit_noise_table(n: int, foot: np.ndarray) -> np.ndarray:
    """The table ``cal`` of :func:`~landsafe.terrain.plane_sigma.calibrated_sigmas` for window size n
    and footprint mask ``foot`` (n^2 booleans)."""
    foot = np.ascontiguousarray(foot, dtype=np.bool_)
    if foot.size != n * n:
        raise ValueError(f"footprint mask has {foot.size} nodes, the {n} x {n} window {n * n}")
    return _table(int(n), foot.tobytes())


if __name__ == "__main__":
    n_arg, radius = int(sys.argv[1]), float(sys.argv[2])
    table = unit_noise_table(n_arg, footprint_mask(n_arg, 1.0, 2.0 * radius))
    print("c   " + " ".join(f"{c:6.2f}" for c in C_GRID))
    for name, row in zip(("f", "V0", "Q"), table):
        print(f"{name:3s} " + " ".join(f"{v:6.3f}" for v in row))
    print("G = %.3f, tau_j^2 =" % table[3, 0], " ".join(f"{v:.3f}" for v in table[3, 2:3 + int(table[3, 1])]))
