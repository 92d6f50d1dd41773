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
(:func:`consensus_windows`); the winner is the same as that of a median per triplet. Steps 2-4
run over chunks of windows of a row with the windows as the vectorised inner loop, each
window's sums still in node order (see :func:`robust_filter`); the residual variance of eq. 7.6
is estimated in one place, :func:`_residual_variance`.

Numerical conventions: heights are taken relative to the window's centre node (so a constant
offset cancels and a flat window gives exactly zero), node coordinates are in pixels inside the
kernel (x east = column offset, y north = minus the row offset) and converted to metres at the
end. Deviations below ``PLANAR_TOLERANCE`` are rounding noise of an exactly planar window and
never make an outlier. When fewer than phi + 1 = 4 inliers remain (or they are collinear), eq.
7.6 is undefined; the window is then fitted on all n^2 nodes and ``n_inliers`` reports n^2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from landsafe.terrain.plane_sigma import calibrated_sigmas_rows, noise_variance_rows

__all__ = ["triplets", "triplet_spacings", "footprint_mask", "outlier_free_probability", "robust_filter",
           "fit_window", "kernel_tables", "WindowFit", "PLANAR_TOLERANCE", "N_PLANE_PARAMETERS"]

N_PLANE_PARAMETERS = 3      # phi of eq. 7.6: g_x, g_y, b
PLANAR_TOLERANCE = 1e-9     # m; deviations from the reference plane below this are rounding noise

# The 12 triplets of Fig. 7-6 on the 3 x 3 lattice, as (row, column) offsets in units of s.
_CORNERS = [(-1, -1), (-1, 1), (1, 1), (1, -1)]
_MIDPOINTS = [(-1, 0), (0, 1), (1, 0), (0, -1)]
_UNIT_TRIPLETS = (
    [tuple(c for k, c in enumerate(_CORNERS) if k != skip) for skip in range(4)]            # 3 corners
    + [tuple(m for k, m in enumerate(_MIDPOINTS) if k != skip) for skip in range(4)]       # 3 midpoints
    + [(c, (c[0], 0), (0, c[1])) for c in _CORNERS]                                         # corner triangles
)


def _check_window(n: int) -> int:
    n = int(n)
    if n < 3 or n % 2 == 0:
        raise ValueError(f"window size n must be an odd integer >= 3, got {n}")
    return n


def triplet_spacings(n: int) -> list[int]:
    """Lattice spacings s (nodes) on which the 12 unit triplets are laid out for window size n."""
    h = (_check_window(n) - 1) // 2
    return sorted({h, (h + 1) // 2}, reverse=True)


def triplets(n: int) -> np.ndarray:
    """Flat node indices (row-major in the n x n window), shape (N, 3), of the consensus triplets."""
    n = _check_window(n)
    h = (n - 1) // 2
    out = [[(h + a * s) * n + (h + b * s) for a, b in tri] for s in triplet_spacings(n) for tri in _UNIT_TRIPLETS]
    return np.asarray(out, dtype=np.int64)


def footprint_mask(n: int, pixel_size: float, footprint_m: float) -> np.ndarray:
    """Nodes {m} of eq. 7.9: inside the footprint circle of diameter d_FP about the window centre."""
    n = _check_window(n)
    h = (n - 1) // 2
    off = np.arange(-h, h + 1) * float(pixel_size)
    return (np.hypot(off[:, None], off[None, :]) <= 0.5 * float(footprint_m) * (1 + 1e-12)).ravel()


def outlier_free_probability(outlier_ratio: float, n_triplets: int) -> float:
    """Eq. 7.1: P ~ 1 - (1 - (1 - eps)^3)^N that at least one triplet is free of outliers."""
    return 1.0 - (1.0 - (1.0 - outlier_ratio) ** 3) ** n_triplets


def _triplet_tables(n: int):
    """Per triplet: the inverse of its 3 x 3 design matrix and the indices of the other nodes."""
    h = (n - 1) // 2
    idx = triplets(n)
    di, dj = np.divmod(np.arange(n * n), n)
    x = (dj - h).astype(float)
    y = -(di - h).astype(float)
    mats = np.empty((len(idx), 3, 3))
    others = np.empty((len(idx), n * n - 3), dtype=np.int64)
    for t, tri in enumerate(idx):
        design = np.column_stack([x[tri], y[tri], np.ones(3)])
        mats[t] = np.linalg.inv(design)
        others[t] = np.setdiff1d(np.arange(n * n), tri)
    return idx, mats, others, x, y


@numba.njit(cache=True, nogil=True, inline="always", error_model="numpy")
def _median6_values(a0, a1, a2, a3, a4, a5):
    """Median of six values by a 12-comparator sorting network (the n = 3 consensus; branch-free)."""
    a0, a5 = min(a0, a5), max(a0, a5)
    a1, a3 = min(a1, a3), max(a1, a3)
    a2, a4 = min(a2, a4), max(a2, a4)
    a1, a2 = min(a1, a2), max(a1, a2)
    a3, a4 = min(a3, a4), max(a3, a4)
    a0, a3 = min(a0, a3), max(a0, a3)
    a2, a5 = min(a2, a5), max(a2, a5)
    # last two stages, (0,1)(2,3)(4,5) then (1,2)(3,4), kept only for the middle pair
    lo = max(max(a0, a1), min(a2, a3))
    hi = min(max(a2, a3), min(a4, a5))
    return 0.5 * (lo + hi)


@numba.njit(cache=True, nogil=True, inline="always", error_model="numpy")
def _cofactors(sxx, sxy, sx, syy, sy, s1):
    """Cofactors (c00, c01, c02, c11, c12, c22) and determinant of the symmetric X^T X (eq. 7.4)."""
    c00 = syy * s1 - sy * sy
    c01 = sy * sx - sxy * s1
    c02 = sxy * sy - syy * sx
    c11 = sxx * s1 - sx * sx
    c12 = sxy * sx - sxx * sy
    c22 = sxx * syy - sxy * sxy
    return c00, c01, c02, c11, c12, c22, sxx * c00 + sxy * c01 + sx * c02


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _solve_normal(sxx, sxy, sx, syy, sy, s1, sxz, syz, sz, inv):
    """Inverse of the symmetric X^T X (eq. 7.4) into ``inv``; returns k = (g_x, g_y, b) or NaNs."""
    c00, c01, c02, c11, c12, c22, det = _cofactors(sxx, sxy, sx, syy, sy, s1)
    scale = sxx * syy * s1
    if not (det > 1e-9 * scale):  # collinear or too few nodes
        return math.nan, math.nan, math.nan
    f = 1.0 / det
    inv[0, 0], inv[0, 1], inv[0, 2] = c00 * f, c01 * f, c02 * f
    inv[1, 0], inv[1, 1], inv[1, 2] = c01 * f, c11 * f, c12 * f
    inv[2, 0], inv[2, 1], inv[2, 2] = c02 * f, c12 * f, c22 * f
    gx = inv[0, 0] * sxz + inv[0, 1] * syz + inv[0, 2] * sz
    gy = inv[1, 0] * sxz + inv[1, 1] * syz + inv[1, 2] * sz
    b = inv[2, 0] * sxz + inv[2, 1] * syz + inv[2, 2] * sz
    return gx, gy, b


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _least_squares(w, x, y, use, inv):
    sxx = sxy = sx = syy = sy = s1 = sxz = syz = sz = 0.0
    for k in range(w.size):
        # branch-free (outliers fall at random): a node not used adds exact zeros
        u = 1.0 if use[k] else 0.0
        xk, yk, zk = x[k] * u, y[k] * u, w[k] * u
        sxx += xk * x[k]
        sxy += xk * y[k]
        sx += xk
        syy += yk * y[k]
        sy += yk
        s1 += u
        sxz += xk * w[k]
        syz += yk * w[k]
        sz += zk
    return _solve_normal(sxx, sxy, sx, syy, sy, s1, sxz, syz, sz, inv)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _lmeds_row3(zpad, i, j0, mats, tri, others, x, y, inv_p2, best, bgx, bgy, bb):
    """LMedS reference planes of the 3 x 3 windows j0 .. j0 + best.size - 1 of output row ``i``
    (the hot n = 3 case).

    The same arithmetic as the general :func:`consensus_windows`, reordered to run the triplets in
    the outer loop and the pixels in a branch-free inner loop over contiguous row views (the
    compiler vectorises it); first minimum wins, as there.
    """
    m = best.size
    for j in range(m):
        best[j] = math.inf
        bgx[j] = bgy[j] = bb[j] = 0.0
    vc = zpad[i + 1, j0 + 1:j0 + 1 + m]
    for t in range(tri.shape[0]):
        m00, m01, m02 = mats[t, 0, 0], mats[t, 0, 1], mats[t, 0, 2]
        m10, m11, m12 = mats[t, 1, 0], mats[t, 1, 1], mats[t, 1, 2]
        m20, m21, m22 = mats[t, 2, 0], mats[t, 2, 1], mats[t, 2, 2]
        ka, kb, kc = tri[t, 0], tri[t, 1], tri[t, 2]
        va = zpad[i + ka // 3, j0 + ka % 3:j0 + ka % 3 + m]
        vb = zpad[i + kb // 3, j0 + kb % 3:j0 + kb % 3 + m]
        vt = zpad[i + kc // 3, j0 + kc % 3:j0 + kc % 3 + m]
        o0, o1, o2, o3, o4, o5 = others[t, 0], others[t, 1], others[t, 2], others[t, 3], others[t, 4], others[t, 5]
        x0, x1, x2, x3, x4, x5 = x[o0], x[o1], x[o2], x[o3], x[o4], x[o5]
        y0, y1, y2, y3, y4, y5 = y[o0], y[o1], y[o2], y[o3], y[o4], y[o5]
        v0 = zpad[i + o0 // 3, j0 + o0 % 3:j0 + o0 % 3 + m]
        v1 = zpad[i + o1 // 3, j0 + o1 % 3:j0 + o1 % 3 + m]
        v2 = zpad[i + o2 // 3, j0 + o2 % 3:j0 + o2 % 3 + m]
        v3 = zpad[i + o3 // 3, j0 + o3 % 3:j0 + o3 % 3 + m]
        v4 = zpad[i + o4 // 3, j0 + o4 % 3:j0 + o4 % 3 + m]
        v5 = zpad[i + o5 // 3, j0 + o5 % 3:j0 + o5 % 3 + m]
        for j in range(m):
            zc = vc[j]
            za = va[j] - zc
            zb = vb[j] - zc
            zt = vt[j] - zc
            gx = m00 * za + m01 * zb + m02 * zt
            gy = m10 * za + m11 * zb + m12 * zt
            b0 = m20 * za + m21 * zb + m22 * zt
            r0 = (v0[j] - zc) - (gx * x0 + gy * y0 + b0)
            r1 = (v1[j] - zc) - (gx * x1 + gy * y1 + b0)
            r2 = (v2[j] - zc) - (gx * x2 + gy * y2 + b0)
            r3 = (v3[j] - zc) - (gx * x3 + gy * y3 + b0)
            r4 = (v4[j] - zc) - (gx * x4 + gy * y4 + b0)
            r5 = (v5[j] - zc) - (gx * x5 + gy * y5 + b0)
            med = _median6_values(r0 * r0, r1 * r1, r2 * r2, r3 * r3, r4 * r4, r5 * r5) / (
                1.0 + (gx * gx + gy * gy) * inv_p2)
            better = med < best[j]
            best[j] = med if better else best[j]
            bgx[j] = gx if better else bgx[j]
            bgy[j] = gy if better else bgy[j]
            bb[j] = b0 if better else bb[j]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _two_smallest_from(buf, m, r):
    """Sum of the r-th and (r + 1)-th smallest (0-based) of buf[:m], r + 1 < m: the values whose
    rank (number below, ties broken by position) is r and r + 1; branch-free, O(m^2) for the few
    values of a narrowed bracket."""
    total = 0.0
    for a in range(m):
        va = buf[a]
        rank = 0
        for b in range(m):
            vb = buf[b]
            rank += (vb < va) | ((vb == va) & (b < a))
        total += va if (rank == r) | (rank == r + 1) else 0.0
    return total


_I64_MIN = np.iinfo(np.int64).min
_I64_MAX = np.iinfo(np.int64).max


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _median_of_row(sqs, bits, t, tri, nn, thr, p1, c1, p2, c2, sq, sqb, small):
    """np.median of the squared vertical residuals of the other nodes of triplet t, stored in
    row t of ``sqs`` (nodes :nn; NaN in the padding), found by vectorised counts, no selection.

    The row goes to ``sq`` with the triplet's own three set to -1 (below every square), so the
    two middle values of the others are the (rank = (nn - 4) // 2 + 3)-th and next smallest
    (0-based). (p1, c1) and (p2, c2) are pivots with the number of values of ``sq`` below them
    already known (the consensus counted them); they narrow the bracket [lo, hi) that holds both
    middle values, and one that falls between the two ends the search at once. Otherwise the
    bracket is narrowed by counting below a pivot interpolated in |r| (first ``thr``, else 0.45
    of the mean square) until a pivot falls between the two (they are the largest value below it
    and the least at or above it) or the bracket holds just the two (its least and largest
    value); only ties that the counts cannot split are gathered into ``small`` and selected.
    The value does not depend on the pivots. Non-negative doubles order as their bit patterns
    (``bits``: ``sqs`` viewed as int64; ``sqb``: scratch of the same type), so the extreme values
    are vectorised integer reductions.
    """
    npad = sqs.shape[1]
    rank = (nn - 4) // 2 + 3
    top_bits = _I64_MIN
    for k in range(nn):
        top_bits = max(top_bits, bits[t, k])
    sqb[0] = top_bits
    top = sqb.view(np.float64)[0]
    for k in range(npad):
        sq[k] = sqs[t, k]
    for q in range(3):
        sq[tri[t, q]] = -1.0
    lo, c_lo = -0.5, 3
    hi, c_hi = 2.0 * top + 1e-300, nn
    pivot = math.nan
    for p, c in ((p1, c1), (p2, c2)):
        if lo < p < hi:
            if c <= rank:
                lo, c_lo = p, c
            elif c >= rank + 2:
                hi, c_hi = p, c
            else:
                pivot = p
    # the two middle values, once found, are the largest value in [a, b) and the least in [c, d)
    found = pivot == pivot
    a, b, c, d = 0.0, pivot, pivot, math.inf
    if not found:
        if c_lo > 3 or c_hi < nn:
            f = min(max((rank + 1.0 - c_lo) / (c_hi - c_lo), 0.05), 0.95)
            r_lo = math.sqrt(max(lo, 0.0))
            pivot = (r_lo + f * (math.sqrt(hi) - r_lo)) ** 2
        elif thr < hi:
            pivot = thr
        else:
            # no usable bound: the median of a squared normal sample is about 0.45 of its mean
            total = 0.0
            for k in range(nn):
                total += sqs[t, k]
            pivot = 0.45 * total / (nn - 3)
    for _ in range(40):
        if found:
            break
        if c_lo == rank and c_hi == rank + 2:
            # [lo, hi) holds exactly the two middle values: its largest and its least
            a, b, c, d = lo, hi, lo, hi
            found = True
            break
        if not (lo < pivot < hi):
            pivot = 0.5 * (lo + hi)
            if not (lo < pivot < hi):
                break
        below = 0
        for k in range(npad):
            below += sq[k] < pivot
        if below <= rank:
            lo, c_lo = pivot, below
        elif below >= rank + 2:
            hi, c_hi = pivot, below
        else:
            # the pivot splits them: the largest below it (never an own -1: rank >= 3) and the
            # least at or above it
            a, b, c, d = 0.0, pivot, pivot, math.inf
            found = True
            break
        # linear interpolation of the rank in |r| between the bracket ends, kept off the ends
        f = min(max((rank + 1.0 - c_lo) / (c_hi - c_lo), 0.05), 0.95)
        r_lo = math.sqrt(max(lo, 0.0))
        pivot = (r_lo + f * (math.sqrt(hi) - r_lo)) ** 2
    if found:
        largest, least = _I64_MIN, _I64_MAX
        for k in range(npad):
            v = sq[k]
            largest = max(largest, bits[t, k] if (a <= v) & (v < b) else _I64_MIN)
            least = min(least, bits[t, k] if (c <= v) & (v < d) else _I64_MAX)
        sqb[0], sqb[1] = largest, least
        return 0.5 * (sqb.view(np.float64)[0] + sqb.view(np.float64)[1])
    # ties the counts cannot split: select among the values of the bracket
    m = 0
    for k in range(npad):     # branch-free gather: every value is written, the kept ones advance m
        v = sq[k]
        small[m] = v
        m += (lo <= v) & (v < hi)
    return 0.5 * _two_smallest_from(small, m, rank - c_lo)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def consensus_windows(src, i, j0, step, m, n, centred, carry, guess, mats, tri, x, y, inv_p2, gx_out, gy_out,
                      b_out, med_out):
    """LMedS reference planes (step 1 of 7.2) of the n x n windows of ``src`` with top-left node
    (i, j0 + j * step), j = 0 .. m - 1: the first triplet (in table order) of least median of the
    point-to-plane distances of the other nodes (vertical residuals scaled by cos(slope), in
    units of the heights). Writes g_x, g_y, b (per pixel, heights relative to the centre node if
    ``centred``) and the least median; a window with a NaN or infinite height gets 0, 0, 0, NaN.

    Exact, with few medians. ``carry``: the bound starts at 1.5 times the previous window's least
    median (windows of a row overlap, so it is close; ``guess``: that of the window before the
    first, inf for none); else at inf. Per window:

    1. float32 residuals of every triplet against the bound, with a margin that covers their
       rounding (|r_32 - r| <= 2e-6 (max |w| + h (|g_x| + |g_y|) + |b|), a generous multiple of
       the 9 float32 roundings involved): a triplet with at most k_lo = (n^2 - 4) / 2 others
       within it has, in double precision too, its median above the bound and is ruled out
       (most are; the float32 pass is twice as wide per vector);
    2. the others' squared residuals in double precision, stored, with their counts below the
       bound (for a triplet before the current winner in table order, and while no median has
       been reached: at or below it) and below the previous window's least median;
    3. of the triplets left, the one with the most below the previous least median (the
       likeliest winner; then the most below the bound) gets its median (:func:`_median_of_row`,
       which starts from both counts) and becomes the bound if it wins; the others are counted
       again on their stored squares, and those with at most k_lo below are dropped for good
       (the bound only falls). If no median lies at or below the first bound, the search starts
       again from inf.

    The winner is the triplet the plain loop "first minimum wins" finds, up to rounding of the
    bound times the norm. Returns the last window's least median (the bound of the next chunk).
    """
    nn = n * n
    npad = -(-nn // 16) * 16             # whole float32 / float64 vectors, no scalar remainder
    h = (n - 1) // 2
    k_lo = (nn - 4) // 2
    n_tri = tri.shape[0]
    xp, yp = np.zeros(npad), np.zeros(npad)
    xp[:nn], yp[:nn] = x, y
    xp32, yp32 = xp.astype(np.float32), yp.astype(np.float32)
    w, w32 = np.full(npad, np.nan), np.full(npad, np.nan, dtype=np.float32)   # NaN pads count nowhere
    sq, small, sqb = np.empty(npad), np.empty(npad), np.empty(2, dtype=np.int64)
    sqs = np.empty((n_tri, npad))
    bits = sqs.view(np.int64)
    gxs, gys, bs, norms, scales = np.empty(n_tri), np.empty(n_tri), np.empty(n_tri), np.empty(n_tri), np.empty(n_tri)
    own = np.empty((n_tri, 3))
    c32 = np.empty(n_tri, dtype=np.int64)
    below, near_count = np.empty(n_tri, dtype=np.int64), np.empty(n_tri, dtype=np.int64)
    alive, stored = np.empty(n_tri, dtype=np.int64), np.empty(n_tri, dtype=np.bool_)
    for j in range(m):
        jj = j0 + j * step
        zc = src[i + h, jj + h] if centred else 0.0
        bad = 0.0
        w_max = 0.0
        for a in range(n):
            for c in range(n):
                v = src[i + a, jj + c] - zc
                w[a * n + c] = v
                w32[a * n + c] = np.float32(v)
                bad += v - v
                w_max = max(w_max, abs(v))
        if not (bad == 0.0):
            guess = math.inf
            gx_out[j] = gy_out[j] = b_out[j] = 0.0
            med_out[j] = math.nan
            continue
        if not carry:
            guess = math.inf
        for t in range(n_tri):
            za, zb, zt = w[tri[t, 0]], w[tri[t, 1]], w[tri[t, 2]]
            gx = mats[t, 0, 0] * za + mats[t, 0, 1] * zb + mats[t, 0, 2] * zt
            gy = mats[t, 1, 0] * za + mats[t, 1, 1] * zb + mats[t, 1, 2] * zt
            b0 = mats[t, 2, 0] * za + mats[t, 2, 1] * zb + mats[t, 2, 2] * zt
            gxs[t], gys[t], bs[t] = gx, gy, b0
            norms[t] = 1.0 + (gx * gx + gy * gy) * inv_p2
            scales[t] = w_max + h * (abs(gx) + abs(gy)) + abs(b0)
            for q in range(3):
                k = tri[t, q]
                r = w[k] - (gx * x[k] + gy * y[k] + b0)
                own[t, q] = r * r
            stored[t] = False
        best = 1.5 * guess
        near = guess
        bt = n_tri          # no median reached yet: an equal one wins, whatever its place
        n_alive = 0
        if best < math.inf:
            for t in range(0, n_tri, 2):       # two triplets a pass (12 per spacing: even), nodes loaded once
                lim = np.float32((math.sqrt(best * norms[t]) + 2e-6 * scales[t] + 1e-30) * (1.0 + 1e-6))
                gx32, gy32, b32 = np.float32(gxs[t]), np.float32(gys[t]), np.float32(bs[t])
                u = t + 1
                lim_u = np.float32((math.sqrt(best * norms[u]) + 2e-6 * scales[u] + 1e-30) * (1.0 + 1e-6))
                gx32_u, gy32_u, b32_u = np.float32(gxs[u]), np.float32(gys[u]), np.float32(bs[u])
                c = 0
                c_u = 0
                for k in range(npad):
                    r32 = w32[k] - (gx32 * xp32[k] + gy32 * yp32[k] + b32)
                    c += abs(r32) <= lim
                    r32 = w32[k] - (gx32_u * xp32[k] + gy32_u * yp32[k] + b32_u)
                    c_u += abs(r32) <= lim_u
                # the own three are within the margin; beyond float32's range no test
                c32[t] = c - 3 if scales[t] < 1e30 else nn
                c32[u] = c_u - 3 if scales[u] < 1e30 else nn
            for t in range(n_tri):
                alive[n_alive] = t
                n_alive += c32[t] > k_lo
        else:
            for t in range(n_tri):
                alive[t] = t
            n_alive = n_tri
        while True:
            kept = 0
            for u in range(n_alive):
                t = alive[u]
                thr = best * norms[t]
                edge = np.nextafter(thr, math.inf) if t < bt else thr      # s < edge: s <= thr for t < bt
                c = 0
                if not stored[t]:
                    gx, gy, b0 = gxs[t], gys[t], bs[t]
                    edge_near = np.nextafter(near * norms[t], math.inf)
                    c_near = 0
                    for k in range(npad):
                        r = w[k] - (gx * xp[k] + gy * yp[k] + b0)
                        s = r * r
                        sqs[t, k] = s
                        c += s < edge
                        c_near += s < edge_near
                    for q in range(3):
                        c_near -= own[t, q] < edge_near
                    near_count[t] = c_near
                    stored[t] = True
                else:
                    for k in range(npad):
                        c += sqs[t, k] < edge
                for q in range(3):
                    c -= own[t, q] < edge
                below[t] = c
                alive[kept] = t
                kept += c > k_lo
            n_alive = kept
            pick = -1
            for u in range(n_alive):
                t = alive[u]
                if pick < 0 or near_count[t] > near_count[pick] or (
                        near_count[t] == near_count[pick] and below[t] > below[pick]):
                    pick = t
            if pick < 0:
                if bt < n_tri:
                    break
                # no median is at or below the guessed bound: start again without one
                best = math.inf
                for t in range(n_tri):
                    alive[t] = t
                n_alive = n_tri
                continue
            norm = norms[pick]
            thr = best * norm
            edge = np.nextafter(thr, math.inf) if pick < bt else thr
            med = _median_of_row(sqs, bits, pick, tri, nn, thr, np.nextafter(near * norm, math.inf),
                                 3 + near_count[pick], edge, 3 + below[pick], sq, sqb, small) / norm
            kept = 0
            for u in range(n_alive):
                t = alive[u]
                alive[kept] = t
                kept += t != pick
            n_alive = kept
            if med < best or (med == best and pick < bt):
                best, bt = med, pick
        guess = best
        gx_out[j], gy_out[j], b_out[j], med_out[j] = gxs[bt], gys[bt], bs[bt], best
    return guess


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
    """:func:`_solve_normal` on the unpacked inlier sums of windows 0 .. m - 1, the windows as the
    vectorised inner loop (the same arithmetic, branch-free); ``eta`` is set to 0 where the
    solution is undefined (fewer than phi + 1 inliers, collinear ones, or nodata)."""
    for j in range(m):
        sxx, sxy, sx, syy, sy, s1 = _unpack_moments(pa[j], pb[j], h)
        c00, c01, c02, c11, c12, c22, det = _cofactors(sxx, sxy, sx, syy, sy, s1)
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
        st[_GX, j], st[_GY, j], st[_B0, j] = _least_squares(w, x, y, use_all, inv)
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


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _write_rows(n, pixel_size, angle_scale, reject, cal, bad, rss, eta, gx, gy, i00, i01, i02, i11, i12, i22, kbest,
                sig2, sigw, pbest, rbest, qg, quad, cw, iw, var_g, var_r, slope, slope_sigma, rough, rough_sigma,
                n_inliers, m):
    """:func:`_write_outputs` on the state rows of windows 0 .. m - 1 into output rows, the
    windows as the vectorised inner loop: every value is computed and the one that applies
    kept (NaN for nodata); the arctangent, a library call, runs in a loop of its own."""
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
    _write_rows(n, pixel_size, angle_scale, reject, cal, st[_BAD, :m], st[_RSS, :m], st[_ETA, :m], st[_GX, :m],
                st[_GY, :m], st[_I00, :m], st[_I01, :m], st[_I02, :m], st[_I11, :m], st[_I12, :m], st[_I22, :m],
                st[_KBEST, :m], st[_SIG2, :m], st[_SIGW, :m], st[_PBEST, :m], st[_RBEST, :m], st[_QG, :m],
                st[_QUAD, :m], st[_CW, :m], st[_IW, :m], st[_VARG, :m], st[_VARR, :m], slope[i, jj],
                slope_sigma[i, jj], rough[i, jj], rough_sigma[i, jj], n_inliers[i, jj], m)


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
                    _lmeds_row3(zpad, i, j0, mats, tri, others, x, y, inv_p2, st[_BEST, :m], st[_GXR, :m],
                                st[_GYR, :m], st[_BR, :m])
                else:
                    guess = consensus_windows(zpad, i, j0, 1, m, n, True, True, guess, mats, tri, x, y, inv_p2,
                                              st[_GXR, :m], st[_GYR, :m], st[_BR, :m], st[_BEST, :m])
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
    from landsafe.terrain.sigma_calibration import unit_noise_table  # it runs this module's estimator

    tri, mats, others, x, y = _triplet_tables(_check_window(n))
    foot = footprint_mask(n, pixel_size, footprint_m)
    return mats, tri, others, x, y, foot, unit_noise_table(n, foot)


def fit_window(window, pixel_size: float, footprint_m: float | None = None, reject_outliers: bool = True,
               outlier_threshold: float = 1.0) -> WindowFit:
    """Robust plane, slope and roughness of one n x n window (n odd); footprint default: n pixels."""
    z = np.asarray(window, dtype=float)
    if z.ndim != 2 or z.shape[0] != z.shape[1]:
        raise ValueError(f"window must be a square 2-D array, got shape {z.shape}")
    n = _check_window(z.shape[0])
    d_fp = n * float(pixel_size) if footprint_m is None else float(footprint_m)
    outs = [np.empty((1, 1)) for _ in range(5)]
    robust_filter(z, float(pixel_size), n, *kernel_tables(n, pixel_size, d_fp), bool(reject_outliers),
                  float(outlier_threshold), 1.0, *outs)
    s, ss, r, rs, eta = (float(o[0, 0]) for o in outs)
    return WindowFit(s, ss, r, rs, int(eta) if math.isfinite(eta) else 0)
