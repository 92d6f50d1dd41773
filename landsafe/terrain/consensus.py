"""Step 1 of the robust plane (thesis 7.2): the node triplets of Fig. 7-6 and the LMedS reference
plane they give (eq. 7.1), for :mod:`landsafe.terrain.robust_plane` and its calibration
(:mod:`landsafe.terrain.sigma_calibration`), which must run the same consensus.

The window's geometry lives here too: the triplets (reading of Fig. 7-6 in the
``robust_plane`` docstring), their design-matrix inverses (:func:`triplet_tables`) and the
footprint nodes {m} of eq. 7.9 (:func:`footprint_mask`). Two consensus kernels give the same
reference plane: :func:`lmeds_row3` for the hot n = 3 case (a median of six by a sorting
network) and :func:`consensus_windows` for any n (few exact medians, most triplets ruled out
by counting).
"""

from __future__ import annotations

import math
from collections import namedtuple

import numba
import numpy as np

__all__ = ["check_window", "triplet_spacings", "triplets", "footprint_mask", "outlier_free_probability",
           "triplet_tables", "lmeds_row3", "consensus_windows", "TripletTables", "ReferencePlanes"]

#: The constant inputs of :func:`consensus_windows` for one window size: per triplet the inverse
#: design matrix ``mats`` (N x 3 x 3) and its three node indices ``tri`` (N x 3), and the node
#: coordinates ``x``, ``y`` (pixels). A namedtuple of arrays, which numba passes as one argument.
TripletTables = namedtuple("TripletTables", "mats tri x y")
#: Where :func:`consensus_windows` writes each window's reference plane: ``gx``, ``gy``, ``b`` and
#: the least median ``med`` (one 1-D array each, a row of the caller's state).
ReferencePlanes = namedtuple("ReferencePlanes", "gx gy b med")

# The 12 triplets of Fig. 7-6 on the 3 x 3 lattice, as (row, column) offsets in units of s.
_CORNERS = [(-1, -1), (-1, 1), (1, 1), (1, -1)]
_MIDPOINTS = [(-1, 0), (0, 1), (1, 0), (0, -1)]
_UNIT_TRIPLETS = (
    [tuple(c for k, c in enumerate(_CORNERS) if k != skip) for skip in range(4)]            # 3 corners
    + [tuple(m for k, m in enumerate(_MIDPOINTS) if k != skip) for skip in range(4)]       # 3 midpoints
    + [(c, (c[0], 0), (0, c[1])) for c in _CORNERS]                                         # corner triangles
)


def check_window(n: int) -> int:
    """``n`` as an int; a ValueError unless it is an odd window size >= 3."""
    n = int(n)
    if n < 3 or n % 2 == 0:
        raise ValueError(f"window size n must be an odd integer >= 3, got {n}")
    return n


def triplet_spacings(n: int) -> list[int]:
    """Lattice spacings s (nodes) on which the 12 unit triplets are laid out for window size n."""
    h = (check_window(n) - 1) // 2
    return sorted({h, (h + 1) // 2}, reverse=True)


def triplets(n: int) -> np.ndarray:
    """Flat node indices (row-major in the n x n window), shape (N, 3), of the consensus triplets."""
    n = check_window(n)
    h = (n - 1) // 2
    out = [[(h + a * s) * n + (h + b * s) for a, b in tri] for s in triplet_spacings(n) for tri in _UNIT_TRIPLETS]
    return np.asarray(out, dtype=np.int64)


def footprint_mask(n: int, pixel_size: float, footprint_m: float) -> np.ndarray:
    """Nodes {m} of eq. 7.9: inside the footprint circle of diameter d_FP about the window centre."""
    n = check_window(n)
    h = (n - 1) // 2
    off = np.arange(-h, h + 1) * float(pixel_size)
    return (np.hypot(off[:, None], off[None, :]) <= 0.5 * float(footprint_m) * (1 + 1e-12)).ravel()


def outlier_free_probability(outlier_ratio: float, n_triplets: int) -> float:
    """Eq. 7.1: P ~ 1 - (1 - (1 - eps)^3)^N that at least one triplet is free of outliers."""
    return 1.0 - (1.0 - (1.0 - outlier_ratio) ** 3) ** n_triplets


def triplet_tables(n: int):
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


@numba.njit(cache=True, nogil=True, error_model="numpy")
def lmeds_row3(zpad, i, j0, mats, tri, others, x, y, inv_p2, best, bgx, bgy, bb):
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
def consensus_windows(src, i, j0, step, m, n, centred, carry, guess, tables, inv_p2, planes):
    """LMedS reference planes (step 1 of 7.2) of the n x n windows of ``src`` with top-left node
    (i, j0 + j * step), j = 0 .. m - 1: the first triplet (in table order, ``tables``: a
    :data:`TripletTables`) of least median of the point-to-plane distances of the other nodes
    (vertical residuals scaled by cos(slope), in units of the heights; ``inv_p2`` = 1 / pixel^2).
    Writes g_x, g_y, b (per pixel, heights relative to the centre node if ``centred``) and the
    least median into ``planes`` (a :data:`ReferencePlanes`); a window with a NaN or infinite
    height gets 0, 0, 0, NaN.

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
    mats, tri, x, y = tables
    gx_out, gy_out, b_out, med_out = planes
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
