"""Oracle of the speed work of issue 15: the robust-plane kernel as it was at main ae9541f.

A frozen copy of ``landsafe.terrain.robust_plane.robust_filter`` (and its helpers) before the
faster consensus and the threaded rows; ``test_kernel_against_oracle`` requires the current
kernel to reproduce it to 1e-9 on random and real DTMs. Do not edit: it is the reference.
Its one change since: with outlier detection the sigmas are those of
:func:`landsafe.terrain.plane_sigma.noise_variance` and ``calibrated_sigmas`` (issue 15, item 2),
called with the same inputs (window, reference plane, threshold, fall-line and p* quadratic
forms, |R|) as in the kernel.
"""

import math

import numba
import numpy as np

from landsafe.terrain.plane_sigma import calibrated_sigmas, noise_variance
from landsafe.terrain.robust_plane import N_PLANE_PARAMETERS, PLANAR_TOLERANCE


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
        if use[k]:
            xk, yk, zk = x[k], y[k], w[k]
            sxx += xk * xk
            sxy += xk * yk
            sx += xk
            syy += yk * yk
            sy += yk
            s1 += 1.0
            sxz += xk * zk
            syz += yk * zk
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
def robust_filter(zpad, pixel_size, n, mats, tri, others, x, y, foot, cal, reject, k_sigma, slope, slope_sigma,
                  rough, rough_sigma, n_inliers):
    """Eq. 7.1-7.13 on every window of ``zpad`` (the output grid padded by h = (n-1)/2 nodes).

    Outputs (shape of ``zpad`` minus 2h per axis, float64, NaN where the window touches NaN):
    slope and slope_sigma in rad, rough and rough_sigma in m, n_inliers (eta). ``reject=False``
    skips the outlier detection (ordinary least squares on all nodes, the "w/o" of Table 7-1);
    ``k_sigma`` is the outlier threshold in units of sigma_w (the thesis: 1).
    """
    h = (n - 1) // 2
    nn = n * n
    rows, cols = slope.shape
    w = np.empty(nn)
    e = np.empty(nn)
    buf = np.empty(nn)
    use = np.empty(nn, dtype=np.bool_)
    inv = np.empty((3, 3))
    n_tri = tri.shape[0]
    m_other = nn - 3
    k_lo = (m_other - 1) // 2
    inv_p2 = 1.0 / (pixel_size * pixel_size)
    row3 = reject and n == 3
    best_row, bgx_row, bgy_row, bb_row = np.empty(cols), np.empty(cols), np.empty(cols), np.empty(cols)
    for i in range(rows):
        if row3:
            _lmeds_row3(zpad, i, mats, tri, others, x, y, inv_p2, best_row, bgx_row, bgy_row, bb_row)
        for j in range(cols):
            zc = zpad[i + h, j + h]
            bad = not math.isfinite(zc)
            k = 0
            for a in range(n):
                for c in range(n):
                    v = zpad[i + a, j + c] - zc
                    bad = bad or not math.isfinite(v)
                    w[k] = v
                    k += 1
            if bad:
                slope[i, j] = math.nan
                slope_sigma[i, j] = math.nan
                rough[i, j] = math.nan
                rough_sigma[i, j] = math.nan
                n_inliers[i, j] = math.nan
                continue
            for k in range(nn):
                use[k] = True
            t_in = math.inf
            if reject:
                # LMedS over the predefined triplets; distances are vertical residuals scaled by
                # cos(slope of the candidate plane), i.e. point-to-plane distances (in m).
                best = math.inf
                bgx, bgy, bb = bgx_row[j], bgy_row[j], bb_row[j]
                for t in range(0 if row3 else n_tri):
                    za, zb, zt = w[tri[t, 0]], w[tri[t, 1]], w[tri[t, 2]]
                    gx = mats[t, 0, 0] * za + mats[t, 0, 1] * zb + mats[t, 0, 2] * zt
                    gy = mats[t, 1, 0] * za + mats[t, 1, 1] * zb + mats[t, 1, 2] * zt
                    b0 = mats[t, 2, 0] * za + mats[t, 2, 1] * zb + mats[t, 2, 2] * zt
                    norm = 1.0 + (gx * gx + gy * gy) * inv_p2
                    thr = best * norm
                    below = 0
                    for q in range(m_other):
                        k = others[t, q]
                        r = w[k] - (gx * x[k] + gy * y[k] + b0)
                        buf[q] = r * r
                        below += buf[q] < thr
                    if below <= k_lo:  # the lower middle value is >= best: this median cannot win
                        continue
                    med = _median(buf, m_other) / norm
                    if med < best:
                        best, bgx, bgy, bb = med, gx, gy, b0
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
                t_in = sigma_w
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
                t_in = math.inf
                gx, gy, b0 = _least_squares(w, x, y, use, inv)
            rss = 0.0
            for k in range(nn):
                if use[k]:
                    r = w[k] - (gx * x[k] + gy * y[k] + b0)
                    rss += r * r
            s2 = rss / (eta - N_PLANE_PARAMETERS)                 # eq. 7.6 (reading: eta - phi)
            mx, my = gx / pixel_size, gy / pixel_size             # m/m
            g = math.sqrt(mx * mx + my * my)
            s = math.atan(g)                                      # eq. 7.7
            if g > 0.0:
                ux, uy = mx / g, my / g
                qg = ux * ux * inv[0, 0] + 2.0 * ux * uy * inv[0, 1] + uy * uy * inv[1, 1]
            else:
                qg = 0.5 * (inv[0, 0] + inv[1, 1])
            var_g = s2 * qg / (pixel_size * pixel_size)          # eq. 7.5 along the fall line
            cs = math.cos(s)
            slope[i, j] = s
            slope_sigma[i, j] = math.sqrt(var_g) * cs * cs        # eq. 7.8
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
            rough[i, j] = rbest
            rough_sigma[i, j] = math.sqrt((1.0 + quad) * s2)      # eq. 7.13
            if reject:
                sig2 = noise_variance(e, mean, var, cal, buf)
                var_g, var_r = calibrated_sigmas(sig2, t_in, qg, quad, pbest, cal)
                slope_sigma[i, j] = math.sqrt(var_g) / pixel_size * cs * cs
                rough_sigma[i, j] = math.sqrt(var_r)
            n_inliers[i, j] = eta
