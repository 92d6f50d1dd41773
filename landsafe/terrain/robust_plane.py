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
by a vectorised count against a bound instead of their median (:func:`_consensus`); the winner
is the same as that of a median per triplet.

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

from landsafe.terrain.plane_sigma import calibrated_sigmas, noise_variance

__all__ = ["triplets", "triplet_spacings", "footprint_mask", "outlier_free_probability", "robust_filter",
           "fit_window", "kernel_tables", "WindowFit", "PLANAR_TOLERANCE", "N_PLANE_PARAMETERS"]

N_PLANE_PARAMETERS = 3      # phi of eq. 7.6: g_x, g_y, b
PLANAR_TOLERANCE = 1e-9     # m; deviations from the reference plane below this are rounding noise
_NEAR = 6                   # a median with at most this many values between it and the bound: by selection passes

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


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _kth_smallest(buf, m, k):
    """k-th smallest (0-based) of buf[:m], partially reordering buf (Hoare quickselect)."""
    lo, hi = 0, m - 1
    while lo < hi:
        pivot = buf[(lo + hi) // 2]
        i, j = lo, hi
        while i <= j:
            while buf[i] < pivot:
                i += 1
            while buf[j] > pivot:
                j -= 1
            if i <= j:
                buf[i], buf[j] = buf[j], buf[i]
                i += 1
                j -= 1
        if k <= j:
            hi = j
        elif k >= i:
            lo = i
        else:
            return buf[k]
    return buf[k]


@numba.njit(cache=True, nogil=True, inline="always", error_model="numpy")
def _median6_values(a0, a1, a2, a3, a4, a5):
    """Median of six values by a 12-comparator sorting network (the n = 3 case; branch-free)."""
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


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _median(buf, m):
    """Median of buf[:m] (general n; the n = 3 consensus uses :func:`_median6_values`)."""
    upper = _kth_smallest(buf, m, m // 2)
    if m % 2 == 1:
        return upper
    lower = buf[0]
    for q in range(1, m // 2):  # after selection buf[:m//2] holds the m//2 smallest values
        if buf[q] > lower:
            lower = buf[q]
    return 0.5 * (lower + upper)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _solve_normal(sxx, sxy, sx, syy, sy, s1, sxz, syz, sz, inv):
    """Inverse of the symmetric X^T X (eq. 7.4) into ``inv``; returns k = (g_x, g_y, b) or NaNs."""
    c00 = syy * s1 - sy * sy
    c01 = sy * sx - sxy * s1
    c02 = sxy * sy - syy * sx
    c11 = sxx * s1 - sx * sx
    c12 = sxy * sx - sxx * sy
    c22 = sxx * syy - sxy * sxy
    det = sxx * c00 + sxy * c01 + sx * c02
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
def _lmeds_row3(zpad, i, mats, tri, others, x, y, inv_p2, best, bgx, bgy, bb):
    """LMedS reference planes of every 3 x 3 window of output row ``i`` (the hot n = 3 case).

    The same arithmetic as the general per-window loop of :func:`robust_filter`, reordered to run
    the triplets in the outer loop and the pixels of the row in a branch-free inner loop (the
    compiler vectorises it); first minimum wins, as there.
    """
    cols = best.size
    for j in range(cols):
        best[j] = math.inf
        bgx[j] = bgy[j] = bb[j] = 0.0
    for t in range(tri.shape[0]):
        m00, m01, m02 = mats[t, 0, 0], mats[t, 0, 1], mats[t, 0, 2]
        m10, m11, m12 = mats[t, 1, 0], mats[t, 1, 1], mats[t, 1, 2]
        m20, m21, m22 = mats[t, 2, 0], mats[t, 2, 1], mats[t, 2, 2]
        ka, kb, kc = tri[t, 0], tri[t, 1], tri[t, 2]
        ra, ca, rb, cb, rc, cc = ka // 3, ka % 3, kb // 3, kb % 3, kc // 3, kc % 3
        o0, o1, o2, o3, o4, o5 = others[t, 0], others[t, 1], others[t, 2], others[t, 3], others[t, 4], others[t, 5]
        x0, x1, x2, x3, x4, x5 = x[o0], x[o1], x[o2], x[o3], x[o4], x[o5]
        y0, y1, y2, y3, y4, y5 = y[o0], y[o1], y[o2], y[o3], y[o4], y[o5]
        p0, p1, p2, p3, p4, p5 = o0 // 3, o1 // 3, o2 // 3, o3 // 3, o4 // 3, o5 // 3
        q0, q1, q2, q3, q4, q5 = o0 % 3, o1 % 3, o2 % 3, o3 % 3, o4 % 3, o5 % 3
        for j in range(cols):
            zc = zpad[i + 1, j + 1]
            za = zpad[i + ra, j + ca] - zc
            zb = zpad[i + rb, j + cb] - zc
            zt = zpad[i + rc, j + cc] - zc
            gx = m00 * za + m01 * zb + m02 * zt
            gy = m10 * za + m11 * zb + m12 * zt
            b0 = m20 * za + m21 * zb + m22 * zt
            r0 = (zpad[i + p0, j + q0] - zc) - (gx * x0 + gy * y0 + b0)
            r1 = (zpad[i + p1, j + q1] - zc) - (gx * x1 + gy * y1 + b0)
            r2 = (zpad[i + p2, j + q2] - zc) - (gx * x2 + gy * y2 + b0)
            r3 = (zpad[i + p3, j + q3] - zc) - (gx * x3 + gy * y3 + b0)
            r4 = (zpad[i + p4, j + q4] - zc) - (gx * x4 + gy * y4 + b0)
            r5 = (zpad[i + p5, j + q5] - zc) - (gx * x5 + gy * y5 + b0)
            med = _median6_values(r0 * r0, r1 * r1, r2 * r2, r3 * r3, r4 * r4, r5 * r5) / (
                1.0 + (gx * gx + gy * gy) * inv_p2)
            better = med < best[j]
            best[j] = med if better else best[j]
            bgx[j] = gx if better else bgx[j]
            bgy[j] = gy if better else bgy[j]
            bb[j] = b0 if better else bb[j]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _count_below(w, x, y, tri, t, gx, gy, b0, thr, or_equal):
    """Number of the other nodes of triplet t whose squared vertical residual is below thr
    (``or_equal``: at or below). The loop runs over all n^2 nodes (contiguous, vectorised) and
    takes the triplet's own three back out, evaluated by the same expression."""
    below = 0
    if or_equal:
        for k in range(w.size):
            r = w[k] - (gx * x[k] + gy * y[k] + b0)
            below += r * r <= thr
    else:
        for k in range(w.size):
            r = w[k] - (gx * x[k] + gy * y[k] + b0)
            below += r * r < thr
    for q in range(3):
        k = tri[t, q]
        r = w[k] - (gx * x[k] + gy * y[k] + b0)
        below -= (r * r <= thr) if or_equal else (r * r < thr)
    return below


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _median_near(w, x, y, others, t, gx, gy, b0, thr, or_equal, below, k_lo, buf):
    """Median of the squared vertical residuals of the other nodes of triplet t (the value of
    :func:`_median`) when few, d = ``below`` - k_lo, more than k_lo of them lie below thr
    (``or_equal``: at or below): the lower middle value is the d-th largest of those below,
    the upper one the (d - 1)-th (for d = 1: the smallest value above); d passes of a selection
    of the largest."""
    m = 0
    above = math.inf
    for q in range(others.shape[1]):
        k = others[t, q]
        r = w[k] - (gx * x[k] + gy * y[k] + b0)
        sq = r * r
        if (sq <= thr) if or_equal else (sq < thr):
            buf[m] = sq
            m += 1
        elif sq < above:
            above = sq
    d = below - k_lo
    for i in range(d):
        top = i
        for q in range(i + 1, m):
            if buf[q] > buf[top]:
                top = q
        buf[i], buf[top] = buf[top], buf[i]
    return 0.5 * (buf[d - 1] + (buf[d - 2] if d >= 2 else above))


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _median_by_counts(w, x, y, tri, t, gx, gy, b0, thr, k_lo, sq, small):
    """Median of the squared vertical residuals of the other nodes of triplet t: the value of
    :func:`_median` on them, found by vectorised counts instead of a selection.

    All n^2 squared residuals go to ``sq`` with the triplet's own three set to -1 (below every
    square), so the two middle values of the others are the (k_lo + 3)-th and (k_lo + 4)-th
    smallest (0-based). A bracket [lo, hi) known to hold both (hi starts at thr, the bound, if
    at least k_lo + 2 others lie below it) is narrowed by counting below an interpolated pivot
    until it holds at most 16 values; those are gathered into ``small`` and selected.
    """
    nn = w.size
    top = 0.0
    for k in range(nn):
        r = w[k] - (gx * x[k] + gy * y[k] + b0)
        sq[k] = r * r
        top = max(top, sq[k])
    for q in range(3):
        sq[tri[t, q]] = -1.0
    rank = k_lo + 3
    lo, c_lo = -0.5, 3
    hi, c_hi = 2.0 * top + 1e-300, nn
    pivot = thr
    for _ in range(40):
        if c_hi - c_lo <= 16:
            break
        if not (lo < pivot < hi):
            pivot = 0.5 * (lo + hi)
            if not (lo < pivot < hi):
                break
        below = 0
        for k in range(nn):
            below += sq[k] < pivot
        if below <= rank:
            lo, c_lo = pivot, below
        elif below >= rank + 2:
            hi, c_hi = pivot, below
        else:
            break  # the lower middle value is below the pivot, the upper one is not: rare; select
        # linear interpolation of the rank between the bracket ends, kept off the ends
        f = (rank + 1.0 - c_lo) / (c_hi - c_lo)
        f = min(max(f, 0.05), 0.95)
        pivot = lo + f * (hi - lo)
    m = 0
    for k in range(nn):
        v = sq[k]
        if lo <= v and v < hi:
            small[m] = v
            m += 1
    lower = _kth_smallest(small, m, rank - c_lo)
    upper = hi
    for q in range(rank - c_lo + 1, m):  # after selection small[k + 1:m] holds the larger values
        if small[q] < upper:
            upper = small[q]
    return 0.5 * (lower + upper)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _consensus(w, x, y, mats, tri, others, inv_p2, k_lo, buf, small, planes, alive, bound):
    """LMedS reference plane of one window: the first triplet (in table order) of least median.

    Distances are vertical residuals scaled by cos(slope of the candidate plane), i.e.
    point-to-plane distances (in m). Exact, with few medians: ``bound`` (1.5 times the previous
    window's least median; inf for none) is the first bound. Every living triplet's distances
    are counted below the bound (for a triplet before the current winner in table order, and
    while no median has been reached: at or below it). With at most k_lo below, its median
    exceeds the bound (strictly where an equal one would win) and it is dropped for good, as the
    bound only falls. Of the others, the one with the most below (the likeliest winner) gets its
    median (:func:`_median_near` when few more than k_lo lie below the bound, else
    :func:`_median_by_counts`), and becomes the bound if it
    wins; the survivors are counted again. If no median lies at or below the first bound, the
    search starts again from inf. The winner is the triplet the plain loop "first minimum
    wins" finds, up to rounding of the bound times the norm.
    ``planes`` (N x 4) and ``alive`` (N) are scratch. Returns (g_x, g_y, b, least median).
    """
    n_tri = tri.shape[0]
    for t in range(n_tri):
        za, zb, zt = w[tri[t, 0]], w[tri[t, 1]], w[tri[t, 2]]
        gx = mats[t, 0, 0] * za + mats[t, 0, 1] * zb + mats[t, 0, 2] * zt
        gy = mats[t, 1, 0] * za + mats[t, 1, 1] * zb + mats[t, 1, 2] * zt
        planes[t, 0], planes[t, 1] = gx, gy
        planes[t, 2] = mats[t, 2, 0] * za + mats[t, 2, 1] * zb + mats[t, 2, 2] * zt
        planes[t, 3] = 1.0 + (gx * gx + gy * gy) * inv_p2
        alive[t] = True
    best = bound
    bt = n_tri          # no median reached yet: an equal one wins, whatever its place
    while True:
        pick = -1
        most = k_lo
        for t in range(n_tri):
            if alive[t]:
                below = _count_below(w, x, y, tri, t, planes[t, 0], planes[t, 1], planes[t, 2],
                                     best * planes[t, 3], t < bt)
                if below <= k_lo:
                    alive[t] = False
                elif below > most:
                    pick, most = t, below
        if pick < 0:
            if bt < n_tri:
                break
            # no median is at or below the guessed bound: start again without one
            best = math.inf
            for t in range(n_tri):
                alive[t] = True
            continue
        gx, gy, b0, norm = planes[pick, 0], planes[pick, 1], planes[pick, 2], planes[pick, 3]
        if most - k_lo <= _NEAR:
            med = _median_near(w, x, y, others, pick, gx, gy, b0, best * norm, pick < bt, most, k_lo, buf)
        else:
            med = _median_by_counts(w, x, y, tri, pick, gx, gy, b0, best * norm, k_lo, buf, small)
        med /= norm
        alive[pick] = False
        if med < best or (med == best and pick < bt):
            best, bt = med, pick
    return planes[bt, 0], planes[bt, 1], planes[bt, 2], best


@numba.njit(cache=True, nogil=True, error_model="numpy")
def robust_filter(zpad, pixel_size, n, mats, tri, others, x, y, foot, cal, reject, k_sigma, slope, slope_sigma,
                  rough, rough_sigma, n_inliers):
    """Eq. 7.1-7.13 on every window of ``zpad`` (the output grid padded by h = (n-1)/2 nodes).

    Outputs (shape of ``zpad`` minus 2h per axis, float64, NaN where the window touches NaN):
    slope and slope_sigma in rad, rough and rough_sigma in m, n_inliers (eta). ``reject=False``
    skips the outlier detection (ordinary least squares on all nodes, the "w/o" of Table 7-1);
    ``k_sigma`` is the outlier threshold in units of sigma_w (the thesis: 1). With outlier
    detection the sigmas are those of :mod:`landsafe.terrain.plane_sigma` (table ``cal``), consistent
    with the truncation; without it, eq. 7.5 / 7.13 as they stand (plain least squares).
    """
    h = (n - 1) // 2
    nn = n * n
    rows, cols = slope.shape
    w = np.empty(nn)
    e = np.empty(nn)
    buf = np.empty(nn)
    use = np.empty(nn, dtype=np.bool_)
    inv = np.empty((3, 3))
    m_other = nn - 3
    k_lo = (m_other - 1) // 2
    inv_p2 = 1.0 / (pixel_size * pixel_size)
    row3 = reject and n == 3
    planes = np.empty((tri.shape[0], 4))
    small = np.empty(nn)
    alive = np.empty(tri.shape[0], dtype=np.bool_)
    best_row, bgx_row, bgy_row, bb_row = np.empty(cols), np.empty(cols), np.empty(cols), np.empty(cols)
    for i in range(rows):
        guess = math.inf
        if row3:
            _lmeds_row3(zpad, i, mats, tri, others, x, y, inv_p2, best_row, bgx_row, bgy_row, bb_row)
        for j in range(cols):
            zc = zpad[i + h, j + h]
            finite = 0.0  # stays 0 unless a height (or zc) is NaN or infinite: branch-free test
            k = 0
            for a in range(n):
                for c in range(n):
                    v = zpad[i + a, j + c] - zc
                    finite += v - v
                    w[k] = v
                    k += 1
            if not (finite == 0.0):
                guess = math.inf
                slope[i, j] = math.nan
                slope_sigma[i, j] = math.nan
                rough[i, j] = math.nan
                rough_sigma[i, j] = math.nan
                n_inliers[i, j] = math.nan
                continue
            for k in range(nn):
                use[k] = True
            thr = math.inf
            if reject:
                # LMedS over the predefined triplets; distances are vertical residuals scaled by
                # cos(slope of the candidate plane), i.e. point-to-plane distances (in m).
                if row3:
                    bgx, bgy, bb = bgx_row[j], bgy_row[j], bb_row[j]
                else:
                    bgx, bgy, bb, guess = _consensus(w, x, y, mats, tri, others, inv_p2, k_lo, buf, small, planes, alive,
                                                   1.5 * guess)
                mean = 0.0
                for k in range(nn):
                    e[k] = w[k] - (bgx * x[k] + bgy * y[k] + bb)
                    mean += e[k]
                mean /= nn
                var = 0.0
                for k in range(nn):
                    var += (e[k] - mean) ** 2
                # the comparison |e_i| <= sigma_w is the same for vertical and normal distances
                sigma_w = max(k_sigma * math.sqrt(var / nn), PLANAR_TOLERANCE)
                for k in range(nn):
                    use[k] = abs(e[k]) <= sigma_w
                thr = sigma_w
            eta = 0
            for k in range(nn):
                eta += use[k]
            gx, gy, b0 = math.nan, math.nan, math.nan
            if eta > N_PLANE_PARAMETERS:
                gx, gy, b0 = _least_squares(w, x, y, use, inv)
            if not math.isfinite(gx):
                for k in range(nn):
                    use[k] = True
                eta = nn
                thr = math.inf
                gx, gy, b0 = _least_squares(w, x, y, use, inv)
            rss = 0.0
            for k in range(nn):
                r = w[k] - (gx * x[k] + gy * y[k] + b0)
                rss += r * r * (1.0 if use[k] else 0.0)
            s2 = rss / (eta - N_PLANE_PARAMETERS)                 # eq. 7.6 (reading: eta - phi)
            mx, my = gx / pixel_size, gy / pixel_size             # m/m
            g = math.sqrt(mx * mx + my * my)
            s = math.atan(g)                                      # eq. 7.7
            if g > 0.0:
                ux, uy = mx / g, my / g
                qg = ux * ux * inv[0, 0] + 2.0 * ux * uy * inv[0, 1] + uy * uy * inv[1, 1]
            else:
                qg = 0.5 * (inv[0, 0] + inv[1, 1])
            cs = math.cos(s)
            slope[i, j] = s
            pbest = -1.0
            rbest = 0.0
            kbest = h * n + h
            for k in range(nn):                                   # eq. 7.9-7.11
                if foot[k]:
                    r = w[k] - (gx * x[k] + gy * y[k] + b0)
                    if abs(r) > pbest:
                        pbest, rbest, kbest = abs(r), r, k
            xs, ys = x[kbest], y[kbest]
            quad = (xs * (inv[0, 0] * xs + inv[0, 1] * ys + inv[0, 2])
                    + ys * (inv[1, 0] * xs + inv[1, 1] * ys + inv[1, 2])
                    + (inv[2, 0] * xs + inv[2, 1] * ys + inv[2, 2]))  # eq. 7.12, row (x, y, 1)
            var_g, var_r = s2 * qg, (1.0 + quad) * s2              # eq. 7.5 along the fall line, 7.13
            if reject:
                sig2 = noise_variance(e, mean, var, cal, buf)
                var_g, var_r = calibrated_sigmas(sig2, thr, qg, quad, pbest, cal)
            slope_sigma[i, j] = math.sqrt(var_g) / pixel_size * cs * cs   # eq. 7.8
            rough[i, j] = rbest
            rough_sigma[i, j] = math.sqrt(var_r)
            n_inliers[i, j] = eta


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
                  float(outlier_threshold), *outs)
    s, ss, r, rs, eta = (float(o[0, 0]) for o in outs)
    return WindowFit(s, ss, r, rs, int(eta) if math.isfinite(eta) else 0)
