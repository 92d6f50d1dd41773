"""Robust mean plane of an n x n DTM window by deterministic consensus (thesis 7.2, eq. 7.1-7.13).

The moving-window filter of 7.2 in one numba kernel, :func:`robust_filter`, that for every
window

1. fits the plane through each of a fixed set of node *triplets* (the deterministic version of
   RANSAC, Fig. 7-6) and keeps the one with the least median of squared distances of the other
   nodes (LMedS, *Johnson et al. 2002*);
2. classifies node i as an outlier if its deviation from that reference plane exceeds the
   standard deviation of the deviations of all n^2 nodes, |e_i| > sigma_w;
3. fits the mean plane z = g_x x + g_y y + b by least squares on the inliers (eq. 7.2-7.4), with
   the residual variance of eq. 7.6 (SPEC-INDEX reading: divided by eta - phi, phi = 3) and the
   gradient covariance of eq. 7.5;
4. turns it into slope and sigma_S (eq. 7.7, 7.8) and the dominant roughness at p* among the
   nodes inside the footprint circle with its sigma_R (eq. 7.9-7.13; SPEC-INDEX reading: the
   design row of p* is (x, y, 1)); with outlier detection both sigmas are calibrated for the
   truncation of step 2 (:mod:`landsafe.terrain.plane_sigma`, SPEC-INDEX "7.2 outlier rule").

Triplets (reading of Fig. 7-6, whose drawing the text does not reproduce). For a 3 x 3 window
the N = 12 triplets are the three families of triangles of the grid that are each closed under
the square's 8 symmetries and avoid the centre node (where the feature that a window is centred
on sits): the 4 triangles of three window corners, the 4 triangles of three edge midpoints and
the 4 corner triangles (a corner and its two adjacent edge midpoints). Generalisation to
n = 2h + 1 > 3: the same 12 triangles on the coarse 3 x 3 lattice {-s, 0, s}^2 of node offsets,
for the spacings s = h and s = ceil(h / 2) (24 triplets for n >= 5). N stays bounded, so the
consensus costs O(N n^2) = O(n^2) per window, as does the least-squares step; eq. 7.1 gives the
probability that at least one triplet is outlier-free. For n >= 5 most triplets are ruled out
by counting, first on float32 residuals with a margin for their rounding, how many nodes lie
within a bound carried from the previous window, instead of taking their median
(:func:`~landsafe.terrain.consensus.consensus_windows`); the winner is the same as that of a median per triplet. Steps 2-4
run over chunks of windows of a row with the windows as the vectorised inner loop, each
window's sums still in node order (see :func:`robust_filter`); the residual variance of eq. 7.6
is estimated in one place, :func:`_residual_variance`.

Modules: the triplets, the window geometry and step 1 are :mod:`landsafe.terrain.consensus`,
the normal equations (eq. 7.2-7.4) :mod:`landsafe.terrain.least_squares`; the unit-noise
calibration of the sigmas (:mod:`landsafe.terrain.sigma_calibration`) runs both, as this
module does, so it never imports this one.

Numerical conventions: heights are taken relative to the window's centre node (so a constant
offset cancels and a flat window gives exactly zero), node coordinates are in pixels inside the
kernel (x east = column offset, y north = minus the row offset) and converted to metres at the
end. Deviations below ``PLANAR_TOLERANCE`` are rounding noise of an exactly planar window and
never make an outlier. When fewer than phi + 1 = 4 inliers remain (or they are collinear), eq.
7.6 is undefined; the window is then fitted on all n^2 nodes and ``n_inliers`` reports n^2.
"""

from __future__ import annotations

import math
from collections import namedtuple
from dataclasses import dataclass

import numba
import numpy as np

from landsafe.terrain.consensus import (ReferencePlanes, TripletTables, check_window, consensus_windows, footprint_mask,
                                       lmeds_row3, triplet_tables)
from landsafe.terrain.least_squares import cofactors, least_squares
from landsafe.terrain.plane_sigma import calibrated_sigmas_rows, noise_variance_rows
from landsafe.terrain.sigma_calibration import unit_noise_table

__all__ = ["robust_filter", "fit_window", "kernel_tables", "WindowFit", "PLANAR_TOLERANCE", "N_PLANE_PARAMETERS"]

N_PLANE_PARAMETERS = 3      # phi of eq. 7.6: g_x, g_y, b
PLANAR_TOLERANCE = 1e-9     # m; deviations from the reference plane below this are rounding noise

# Rows of the per-pixel state of one chunk of windows (see :func:`robust_filter`).
(_ZC, _BAD, _BEST, _GXR, _GYR, _BR, _SIGW, _MEAN, _VAR, _S1, _SXX, _SXZ, _SYZ, _SZ,
 _GX, _GY, _B0, _I00, _I01, _I02, _I11, _I12, _I22, _ETA, _RSS, _PBEST, _RBEST, _KBEST, _SIG2, _QG, _QUAD, _CW,
 _IW, _VARG, _VARR) = range(35)
_N_STATE = 35
_CHUNK = 128    # windows of a row processed together: their state rows stay in the L1 cache


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _window_nodes(zpad, i, j0, n, zc, bad, m):
    """Centre heights and nodata test of windows j0 .. j0 + m - 1 of output row i: ``bad`` stays
    0 unless a height of the window (or its centre) is NaN or infinite (branch-free)."""
    h = (n - 1) // 2
    vc = zpad[i + h, j0 + h:j0 + h + m]
    for j in range(m):
        zc[j] = vc[j]
        bad[j] = 0.0
    for a in range(n):
        for c in range(n):
            v = zpad[i + a, j0 + c:j0 + c + m]
            for j in range(m):
                d = v[j] - zc[j]
                bad[j] += d - d


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _gather(zpad, i, j, n, zc, w):
    """Heights of window (i, j), row-major, relative to its centre height zc, into w."""
    k = 0
    for a in range(n):
        row = zpad[i + a, j:j + n]
        for c in range(n):
            w[k] = row[c] - zc
            k += 1


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _outlier_bound(zpad, i, j0, n, x, y, k_sigma, zc, gxr, gyr, br, mean, var, sigw, e, m):
    """Outlier threshold k sigma_w of each window: sigma_w = standard deviation of the deviations
    e of all n^2 nodes from the reference plane (7.2), kept in ``e[k, j]`` (node k, window j) for
    the noise sigma. Each window's sums run over its nodes in order, as in a per-window loop; the
    windows are the vectorised inner loop."""
    nn = n * n
    for j in range(m):
        mean[j] = var[j] = 0.0
    for k in range(nn):
        v = zpad[i + k // n, j0 + k % n:j0 + k % n + m]
        xk, yk = x[k], y[k]
        ek = e[k, :m]
        for j in range(m):
            ek[j] = (v[j] - zc[j]) - (gxr[j] * xk + gyr[j] * yk + br[j])
            mean[j] += ek[j]
    for j in range(m):
        mean[j] /= nn
    for k in range(nn):
        ek = e[k, :m]
        for j in range(m):
            d = ek[j] - mean[j]
            var[j] += d * d
    for j in range(m):
        # the comparison |e_i| <= sigma_w is the same for vertical and normal distances
        sigw[j] = max(k_sigma * math.sqrt(var[j] / nn), PLANAR_TOLERANCE)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _inlier_sums(zpad, i, j0, n, x, y, zc, gxr, gyr, br, sigw, pa, pb, sxz, syz, sz, use, m):
    """Sums of X^T X and X^T z over the inliers |e_i| <= k sigma_w (eq. 7.4) and the inlier mask
    ``use`` (n^2 x m, 1.0 / 0.0), windows vectorised. Branch-free: an outlier adds exact zeros.

    The six sums of X^T X are integers (x, y are node offsets), so their order does not matter:
    they are carried packed in two exact float64 sums of the shifted coordinates X = x + h,
    Y = y + h (pa = S1 + 2^8 SX + 2^20 SY, pb = SXX + 2^16 SXY + 2^32 SYY; all below
    2^53 for n <= 15) and unpacked by :func:`_unpack_moments`. X^T z is summed in node order.
    """
    nn = n * n
    h = (n - 1) // 2
    for j in range(m):
        pa[j] = pb[j] = sxz[j] = syz[j] = sz[j] = 0.0
    for k in range(nn):
        v = zpad[i + k // n, j0 + k % n:j0 + k % n + m]
        xk, yk = x[k], y[k]
        xs, ys = xk + h, yk + h
        ak = 1.0 + xs * 256.0 + ys * 1048576.0
        bk = xs * xs + xs * ys * 65536.0 + ys * ys * 4294967296.0
        uk = use[k, :m]
        for j in range(m):
            d = v[j] - zc[j]
            u = 1.0 if abs(d - (gxr[j] * xk + gyr[j] * yk + br[j])) <= sigw[j] else 0.0
            uk[j] = u
            pa[j] += ak * u
            pb[j] += bk * u
            sxz[j] += (xk * u) * d
            syz[j] += (yk * u) * d
            sz[j] += d * u


@numba.njit(cache=True, nogil=True, inline="always", error_model="numpy")
def _unpack_moments(pa, pb, h):
    """(sxx, sxy, sx, syy, sy, s1) of the inliers from the packed sums of :func:`_inlier_sums`
    (exact integer arithmetic)."""
    sy_ = math.floor(pa / 1048576.0)
    rest = pa - sy_ * 1048576.0
    sx_ = math.floor(rest / 256.0)
    s1 = rest - sx_ * 256.0
    syy_ = math.floor(pb / 4294967296.0)
    rest = pb - syy_ * 4294967296.0
    sxy_ = math.floor(rest / 65536.0)
    sxx_ = rest - sxy_ * 65536.0
    sx, sy = sx_ - h * s1, sy_ - h * s1
    sxx = sxx_ - 2.0 * h * sx_ + h * h * s1
    sxy = sxy_ - h * sx_ - h * sy_ + h * h * s1
    syy = syy_ - 2.0 * h * sy_ + h * h * s1
    return sxx, sxy, sx, syy, sy, s1


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _solve_rows(pa, pb, sxz, syz, sz, h, gx, gy, b0, eta, i00, i01, i02, i11, i12, i22, m):
    """:func:`solve_normal` on the unpacked inlier sums of windows 0 .. m - 1, the windows as the
    vectorised inner loop (the same arithmetic, branch-free); ``eta`` is set to 0 where the
    solution is undefined (fewer than phi + 1 inliers, collinear ones, or nodata)."""
    for j in range(m):
        sxx, sxy, sx, syy, sy, s1 = _unpack_moments(pa[j], pb[j], h)
        c00, c01, c02, c11, c12, c22, det = cofactors(sxx, sxy, sx, syy, sy, s1)
        f = 1.0 / det
        a00, a01, a02, a11, a12, a22 = c00 * f, c01 * f, c02 * f, c11 * f, c12 * f, c22 * f
        zx, zy, z1 = sxz[j], syz[j], sz[j]
        g_x = a00 * zx + a01 * zy + a02 * z1
        ok = (s1 > N_PLANE_PARAMETERS) & (det > 1e-9 * (sxx * syy * s1)) & math.isfinite(g_x)
        gx[j] = g_x
        gy[j] = a01 * zx + a11 * zy + a12 * z1
        b0[j] = a02 * zx + a12 * zy + a22 * z1
        eta[j] = s1 if ok else 0.0
        i00[j], i01[j], i02[j], i11[j], i12[j], i22[j] = a00, a01, a02, a11, a12, a22


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _solve_chunk(zpad, i, j0, n, x, y, w, use_all, inv, st, use, m):
    """Mean plane k = (g_x, g_y, b) and (X^T X)^-1 of each window (eq. 7.2-7.4). With fewer than
    phi + 1 inliers, or collinear ones, the window is fitted on all n^2 nodes (``use`` set to 1)."""
    nn = n * n
    _solve_rows(st[_S1, :m], st[_SXX, :m], st[_SXZ, :m], st[_SYZ, :m], st[_SZ, :m], float((n - 1) // 2), st[_GX, :m],
                st[_GY, :m], st[_B0, :m], st[_ETA, :m], st[_I00, :m], st[_I01, :m], st[_I02, :m], st[_I11, :m],
                st[_I12, :m], st[_I22, :m], m)
    for j in range(m):
        if not (st[_BAD, j] == 0.0 and st[_ETA, j] == 0.0):
            continue
        _gather(zpad, i, j0 + j, n, st[_ZC, j], w)
        for k in range(nn):
            use_all[k] = True
        st[_GX, j], st[_GY, j], st[_B0, j] = least_squares(w, x, y, use_all, inv)
        st[_ETA, j] = nn
        st[_SIGW, j] = math.inf       # no threshold applied: plane_sigma's untruncated limit
        for k in range(nn):
            use[k, j] = 1.0
        st[_I00, j], st[_I01, j], st[_I02, j] = inv[0, 0], inv[0, 1], inv[0, 2]
        st[_I11, j], st[_I12, j], st[_I22, j] = inv[1, 1], inv[1, 2], inv[2, 2]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _residuals(zpad, i, j0, n, x, y, foot, zc, gx, gy, b0, rss, pbest, rbest, kbest, use, m):
    """Residual sum of squares of the fitted nodes (eq. 7.6) and the footprint node p* of largest
    |z - z0| (eq. 7.9-7.11, first one on ties), windows vectorised."""
    nn = n * n
    h = (n - 1) // 2
    for j in range(m):
        rss[j] = 0.0
        pbest[j] = -1.0
        rbest[j] = 0.0
        kbest[j] = float(h * n + h)
    for k in range(nn):
        v = zpad[i + k // n, j0 + k % n:j0 + k % n + m]
        xk, yk, kf = x[k], y[k], float(k)
        uk = use[k, :m]
        if foot[k]:
            for j in range(m):
                r = (v[j] - zc[j]) - (gx[j] * xk + gy[j] * yk + b0[j])
                rss[j] += r * r * uk[j]
                better = abs(r) > pbest[j]
                pbest[j] = max(abs(r), pbest[j])
                rbest[j] = r if better else rbest[j]
                kbest[j] = kf if better else kbest[j]
        else:
            for j in range(m):
                r = (v[j] - zc[j]) - (gx[j] * xk + gy[j] * yk + b0[j])
                rss[j] += r * r * uk[j]


@numba.njit(cache=True, nogil=True, inline="always", error_model="numpy")
def _residual_variance(rss, eta):
    """sigma^2 of eq. 7.6 (SPEC-INDEX reading: divided by eta - phi); the one place where the
    residual variance behind sigma_S and sigma_R is estimated."""
    return rss / (eta - N_PLANE_PARAMETERS)


#: Per-window state rows that :func:`_write_rows` reads (the fit of eq. 7.2-7.6 and p* of eq.
#: 7.9-7.11), the rows it uses as scratch (eq. 7.5, 7.12, 7.13 and the calibration), and the
#: five output rows it writes: namedtuples of 1-D arrays, which numba passes as one argument each.
FitRows = namedtuple("FitRows", "bad rss eta gx gy i00 i01 i02 i11 i12 i22 kbest sig2 sigw pbest rbest")
SigmaRows = namedtuple("SigmaRows", "qg quad cw iw var_g var_r")
OutputRows = namedtuple("OutputRows", "slope slope_sigma rough rough_sigma n_inliers")


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _write_rows(n, pixel_size, angle_scale, reject, cal, fit, scratch, out, m):
    """:func:`_write_outputs` on the state rows of windows 0 .. m - 1 (``fit``: a :data:`FitRows`,
    ``scratch``: a :data:`SigmaRows`) into output rows (``out``: an :data:`OutputRows`), the
    windows as the vectorised inner loop: every value is computed and the one that applies
    kept (NaN for nodata); the arctangent, a library call, runs in a loop of its own."""
    bad, rss, eta, gx, gy, i00, i01, i02, i11, i12, i22, kbest, sig2, sigw, pbest, rbest = fit
    qg, quad, cw, iw, var_g, var_r = scratch
    slope, slope_sigma, rough, rough_sigma, n_inliers = out
    h = (n - 1) // 2
    for j in range(m):
        a00, a01, a02, a11, a12, a22 = i00[j], i01[j], i02[j], i11[j], i12[j], i22[j]
        mx, my = gx[j] / pixel_size, gy[j] / pixel_size               # m/m
        g = math.sqrt(mx * mx + my * my)
        ux, uy = mx / g, my / g
        qg[j] = ux * ux * a00 + 2.0 * ux * uy * a01 + uy * uy * a11 if g > 0.0 else 0.5 * (a00 + a11)
        # node offsets of p* (the x, y of the kernel tables) from its index, exactly
        row = math.floor(kbest[j] / n)
        xs, ys = kbest[j] - row * n - h, h - row
        quad[j] = (xs * (a00 * xs + a01 * ys + a02)
                   + ys * (a01 * xs + a11 * ys + a12)
                   + (a02 * xs + a12 * ys + a22))                     # eq. 7.12, row (x, y, 1)
        slope[j] = g                                                  # the gradient, for the last loop
    if reject:
        calibrated_sigmas_rows(sig2, sigw, qg, quad, pbest, cal, cw, iw, var_g, var_r, m)
    else:
        for j in range(m):
            s2 = _residual_variance(rss[j], eta[j])
            var_g[j], var_r[j] = s2 * qg[j], (1.0 + quad[j]) * s2     # eq. 7.5 along the fall line, 7.13
    for j in range(m):
        ok = bad[j] == 0.0
        g = slope[j]
        # eq. 7.8: cos^2(arctan g) = 1 / (1 + g^2)
        slope_sigma[j] = math.sqrt(var_g[j]) / pixel_size / (1.0 + g * g) * angle_scale if ok else math.nan
        rough[j] = rbest[j] if ok else math.nan
        rough_sigma[j] = math.sqrt(var_r[j]) if ok else math.nan
        n_inliers[j] = eta[j] if ok else math.nan
        slope[j] = g if ok else math.nan
    for j in range(m):
        slope[j] = math.atan(slope[j]) * angle_scale                  # eq. 7.7


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _write_outputs(i, j0, n, pixel_size, angle_scale, reject, cal, st, m, slope, slope_sigma, rough, rough_sigma,
                   n_inliers):
    """Slope and sigma_S (eq. 7.5, 7.7, 7.8), roughness and sigma_R (eq. 7.10-7.13) and eta of the
    windows j0 .. j0 + m - 1 of row i; NaN where the window touches nodata. With outlier detection
    the sigmas are calibrated for its truncation (:mod:`landsafe.terrain.plane_sigma`)."""
    jj = slice(j0, j0 + m)
    fit = FitRows(st[_BAD, :m], st[_RSS, :m], st[_ETA, :m], st[_GX, :m], st[_GY, :m], st[_I00, :m], st[_I01, :m],
                  st[_I02, :m], st[_I11, :m], st[_I12, :m], st[_I22, :m], st[_KBEST, :m], st[_SIG2, :m],
                  st[_SIGW, :m], st[_PBEST, :m], st[_RBEST, :m])
    scratch = SigmaRows(st[_QG, :m], st[_QUAD, :m], st[_CW, :m], st[_IW, :m], st[_VARG, :m], st[_VARR, :m])
    out = OutputRows(slope[i, jj], slope_sigma[i, jj], rough[i, jj], rough_sigma[i, jj], n_inliers[i, jj])
    _write_rows(n, pixel_size, angle_scale, reject, cal, fit, scratch, out, m)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def robust_filter(zpad, pixel_size, n, mats, tri, others, x, y, foot, cal, reject, k_sigma, angle_scale, slope,
                  slope_sigma, rough, rough_sigma, n_inliers):
    """Eq. 7.1-7.13 on every window of ``zpad`` (the output grid padded by h = (n-1)/2 nodes).

    Outputs (shape of ``zpad`` minus 2h per axis, float64, NaN where the window touches NaN):
    slope and slope_sigma in rad times ``angle_scale`` (1; 180 / pi for degrees), rough and
    rough_sigma in m, n_inliers (eta). ``reject=False``
    skips the outlier detection (ordinary least squares on all nodes, the "w/o" of Table 7-1);
    ``k_sigma`` is the outlier threshold in units of sigma_w (the thesis: 1). With outlier
    detection the sigmas are those of :mod:`landsafe.terrain.plane_sigma` (table ``cal``), consistent
    with the truncation; without it, eq. 7.5 / 7.13 as they stand (plain least squares).

    A row is done in chunks of windows, step by step over all windows of the chunk (consensus,
    outlier threshold, inlier sums, solve, residuals, outputs), so that every sum over a window's
    nodes runs in node order, as in a per-window loop, while the windows form the vectorised
    inner loop.
    """
    nn = n * n
    rows, cols = slope.shape
    ch = max(min(cols, _CHUNK), 1)
    st = np.empty((_N_STATE, ch))
    use = np.empty((nn, ch))
    w = np.empty(nn)
    e = np.empty((nn, ch))
    n_out = int(cal[3, 1])
    top, val, acc, cand = np.empty((n_out, ch)), np.empty((n_out, ch)), np.empty((8, ch)), np.empty((nn, ch))
    use_all = np.empty(nn, dtype=np.bool_)
    inv = np.empty((3, 3))
    inv_p2 = 1.0 / (pixel_size * pixel_size)
    tables = TripletTables(mats, tri, x, y)
    for i in range(rows):
        guess = math.inf
        for j0 in range(0, cols, ch):
            m = min(ch, cols - j0)
            _window_nodes(zpad, i, j0, n, st[_ZC, :m], st[_BAD, :m], m)
            if not reject:
                for j in range(m):
                    st[_GXR, j] = st[_GYR, j] = st[_BR, j] = 0.0
                    st[_SIGW, j] = math.inf
            else:
                if n == 3:
                    lmeds_row3(zpad, i, j0, mats, tri, others, x, y, inv_p2, st[_BEST, :m], st[_GXR, :m],
                                st[_GYR, :m], st[_BR, :m])
                else:
                    guess = consensus_windows(zpad, i, j0, 1, m, n, True, True, guess, tables, inv_p2,
                                              ReferencePlanes(st[_GXR, :m], st[_GYR, :m], st[_BR, :m], st[_BEST, :m]))
                _outlier_bound(zpad, i, j0, n, x, y, k_sigma, st[_ZC, :m], st[_GXR, :m], st[_GYR, :m], st[_BR, :m],
                               st[_MEAN, :m], st[_VAR, :m], st[_SIGW, :m], e, m)
                noise_variance_rows(e, st[_MEAN, :m], st[_VAR, :m], cal, top, val, acc, cand, st[_SIG2, :m], m)
            _inlier_sums(zpad, i, j0, n, x, y, st[_ZC, :m], st[_GXR, :m], st[_GYR, :m], st[_BR, :m], st[_SIGW, :m],
                         st[_S1, :m], st[_SXX, :m], st[_SXZ, :m], st[_SYZ, :m], st[_SZ, :m], use, m)
            _solve_chunk(zpad, i, j0, n, x, y, w, use_all, inv, st, use, m)
            _residuals(zpad, i, j0, n, x, y, foot, st[_ZC, :m], st[_GX, :m], st[_GY, :m], st[_B0, :m], st[_RSS, :m],
                       st[_PBEST, :m], st[_RBEST, :m], st[_KBEST, :m], use, m)
            _write_outputs(i, j0, n, pixel_size, angle_scale, reject, cal, st, m, slope, slope_sigma, rough,
                           rough_sigma, n_inliers)


@dataclass(frozen=True)
class WindowFit:
    """Result of eq. 7.1-7.13 for one window (SI: rad, m)."""

    slope: float
    slope_sigma: float
    roughness: float
    roughness_sigma: float
    n_inliers: int


def kernel_tables(n: int, pixel_size: float, footprint_m: float):
    """Constant inputs of :func:`robust_filter` for window size n: (mats, tri, others, x, y, foot, cal)."""
    tri, mats, others, x, y = triplet_tables(check_window(n))
    foot = footprint_mask(n, pixel_size, footprint_m)
    return mats, tri, others, x, y, foot, unit_noise_table(n, foot)


def fit_window(window, pixel_size: float, footprint_m: float | None = None, reject_outliers: bool = True,
               outlier_threshold: float = 1.0) -> WindowFit:
    """Robust plane, slope and roughness of one n x n window (n odd); footprint default: n pixels."""
    z = np.asarray(window, dtype=float)
    if z.ndim != 2 or z.shape[0] != z.shape[1]:
        raise ValueError(f"window must be a square 2-D array, got shape {z.shape}")
    n = check_window(z.shape[0])
    d_fp = n * float(pixel_size) if footprint_m is None else float(footprint_m)
    outs = [np.empty((1, 1)) for _ in range(5)]
    robust_filter(z, float(pixel_size), n, *kernel_tables(n, pixel_size, d_fp), bool(reject_outliers),
                  float(outlier_threshold), 1.0, *outs)
    s, ss, r, rs, eta = (float(o[0, 0]) for o in outs)
    return WindowFit(s, ss, r, rs, int(eta) if math.isfinite(eta) else 0)
