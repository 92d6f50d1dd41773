"""Sigmas of the robust plane that stay consistent under the 1 sigma_w inlier rule (eq. 7.5-7.13).

SPEC-INDEX "7.2 outlier rule": the inliers stay those of the thesis (|e_i| <= k sigma_w), but the
sigma of eq. 7.6 that feeds sigma_S (eq. 7.8) and sigma_R (eq. 7.13) must be consistent with
that truncation. Eq. 7.5 and 7.6 describe least squares on a fixed set of nodes; the inlier set
is chosen from the same heights, which truncates the residuals (eq. 7.6 then under-estimates
sigma^2 about threefold) and pulls the refit towards the three-node reference plane (the slope
scatters 1.5-2.1 times more than eq. 7.5 says). Both are properties of the whole estimator
(consensus, threshold, refit), so they are taken from that estimator.

**Equivariance.** Consensus, threshold and refit commute with z -> a z + (plane) (exactly with
vertical distances; with the thesis's normal distances to first order in the spread of the
candidate slopes). Under Gaussian noise of sigma on a plane, with the threshold at c sigma, the
gradient error is sigma times that of unit noise with the threshold at c: its covariance is
sigma^2 f(c) (X^T X)^-1 (along the fall line; f = 1 without truncation, eq. 7.5), and the
roughness of noise alone, R = the residual of largest modulus among the footprint nodes {m}
(eq. 7.9-7.11), has E[R^2] = V0(c) sigma^2. f, V0, and the (1 - ALPHA) quantile Q(c) of |R| /
sigma are tables per window geometry from a seeded Monte Carlo at unit noise
(:mod:`landsafe.terrain.sigma_calibration`), as are the constants G and tau_j^2 below.

**Per window** (:func:`noise_variance`, then :func:`calibrated_sigmas`), from the deviations
e_i of all n^2 nodes from the LMedS reference plane (those sigma_w is the standard deviation of)
and the threshold t = k sigma_w:

1. *The noise sigma, robust to features.* The generalised extreme-studentised-deviate test
   (Rosner 1983; Grubbs's test repeated, which a feature of several nodes cannot mask): the
   nodes beyond ``CANDIDATE`` sigma_w are taken out one by one in order of |e_i - mean e|, up
   to J = min(n^2 // 4, 12);
   R_j = the deviation of the j-th from the mean of the nodes still in, over their standard
   deviation. The j* nodes up to the last j with R_j > G (G: the (1 - ALPHA) quantile of R_1
   for noise alone) are features and are left out; sigma^2 = s_j*^2 / tau_j*^2, s_j* the
   standard deviation of the nodes kept, tau_j^2 its mean at unit noise with j nodes of the
   window far out. On noise alone this is the scale of all n^2 nodes (not of the truncated
   inliers); a boulder or a rim no longer inflates it.
2. *The truncation point* c = t / sigma in noise units: ~1 on noise alone, larger when a
   feature inflates sigma_w (then the truncation fades: f -> 1).
3. sigma_g^2 = f(c) sigma^2 u^T (X^T X)^-1 u / r_DTM^2 (eq. 7.5 along the fall line, inflated by
   the refit's pull towards the reference plane), sigma_S = sigma_g cos^2 S (eq. 7.8).
4. sigma_R is the scatter of R as an estimate of the true roughness at p*, which R_ub = R +
   k sigma_R needs. If |R| / sigma exceeds Q(c), noise alone explains R at level ALPHA only, p*
   is fixed by a feature and the error of R is that of one node's prediction, sigma_R^2 =
   (1 + f(c) x*^T (X^T X)^-1 x*) sigma^2 (eq. 7.13 with the inflated plane covariance).
   Otherwise p* is the node noise made largest and sigma_R^2 = V0(c) sigma^2 (the order
   statistic, 2-3 sigma: larger than eq. 7.13's one-node error).

ALPHA = 0.05 is the thesis's confidence level of the upper bounds of 8.2 (95 %).

The table ``cal`` has the rows f, V0, Q over the columns c = C_GRID (the last, c = inf: no
truncation, the all-node fit of a degenerate window, f = 1 exactly) and a fourth row holding
(G, J, tau_0^2, ..., tau_J^2).
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["C_GRID", "ALPHA", "noise_variance", "noise_variance_rows", "calibrated_sigmas", "calibrated_sigmas_rows"]

# Truncation points c (threshold / noise sigma) of the table; dense where f and V0 bend (c ~ 1-3).
C_GRID = np.array([0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.35, 1.5, 1.7, 1.9, 2.1, 2.4, 2.7, 3.0, 3.4, 3.9, 4.5,
                   5.2, 6.0, 7.0, 8.0, math.inf])
ALPHA = 0.05
# Nodes nearer than this (in sigma_w) to the mean deviation are never left out as features: a
# feature filling at most a quarter of the window (J <= n^2 / 4) lies sqrt(3) sigma_w or more
# from the mean, and noise needs G > 2.5 sigma_w; so only nodes beyond are ordered (speed).
CANDIDATE = 1.5
_ROWS_DEPTH = 3     # deepest candidate list noise_variance_rows fills from all nodes, not gathered candidates (speed)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def noise_variance(e, mean, ss, cal, buf):
    """sigma^2 of the noise (module docstring, step 1) from the deviations ``e`` of the n^2 nodes
    from the LMedS reference plane, their ``mean`` and the sum ``ss`` of (e - mean)^2 (sigma_w's).

    ``buf``: scratch of at least 2 J values. One pass keeps the J largest |e - mean| beyond
    ``CANDIDATE`` sigma_w in order (the only nodes the test can leave out); the test then runs on
    those alone.
    """
    nn = e.size
    if not (ss > 0.0):
        return 0.0                                            # exactly planar: no scatter
    n_out = int(cal[3, 1])
    floor = CANDIDATE * math.sqrt(ss / nn)
    for q in range(n_out):
        buf[q] = floor
    found = 0
    for k in range(nn):
        d = abs(e[k] - mean)
        if d > buf[n_out - 1]:
            found += 1
            q = n_out - 1
            while q > 0 and buf[q - 1] < d:                   # insert, keeping buf[:J] descending
                buf[q], buf[n_out + q] = buf[q - 1], buf[n_out + q - 1]
                q -= 1
            buf[q], buf[n_out + q] = d, e[k]
    g2 = cal[3, 0] * cal[3, 0]
    sig2 = ss / nn / cal[3, 2]
    s1, s2k, kept = mean * nn, ss + mean * mean * nn, nn     # sums of e and e^2 over the nodes kept
    for j in range(1, min(found, n_out) + 1):
        ec = buf[n_out + j - 1]
        mk = s1 / kept
        var_k = max(s2k / kept - mk * mk, 0.0)
        out = (ec - mk) * (ec - mk) > g2 * var_k             # R_j > G
        s1, s2k, kept = s1 - ec, s2k - ec * ec, kept - 1
        if out:
            mk = s1 / kept
            sig2 = max(s2k / kept - mk * mk, 0.0) / cal[3, 2 + j]
    return sig2


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _insert_rows(ek, mean, live, top, val, depth, m):
    """One node ``ek[j]`` of each window j into its descending candidate list (|e - mean| in
    ``top``, e in ``val``; depth x m), for the windows where ``live[j]`` is nonzero (elsewhere
    the node ranks below every list entry, so nothing moves)."""
    # place q after inserting d: unchanged if top[q] >= d (an equal value stays above), d if
    # only top[q - 1] >= d, else top[q - 1] moves down; q descending still reads the old q - 1.
    # All loads come first so that the selects need no branch (and vectorise).
    for q in range(depth - 1, 0, -1):
        tq, vq, tp, vp = top[q, :m], val[q, :m], top[q - 1, :m], val[q - 1, :m]
        for j in range(m):
            ev, t0, t1, v0, v1 = ek[j], tq[j], tp[j], vq[j], vp[j]
            d = abs(ev - mean[j]) if live[j] else -1.0
            stay, here = t0 >= d, t1 >= d
            a = ev if here else v1
            b = d if here else t1
            vq[j] = v0 if stay else a
            tq[j] = t0 if stay else b
    tq, vq = top[0, :m], val[0, :m]
    for j in range(m):
        ev, t0, v0 = ek[j], tq[j], vq[j]
        d = abs(ev - mean[j]) if live[j] else -1.0
        stay = t0 >= d
        vq[j] = v0 if stay else ev
        tq[j] = t0 if stay else d


@numba.njit(cache=True, nogil=True, error_model="numpy")
def noise_variance_rows(e, mean, ss, cal, top, val, acc, cand, sig2, m):
    """:func:`noise_variance` of windows 0 .. m - 1 at once (the kernel's row chunks): ``e[k, j]``
    is the deviation of node k of window j; ``mean``, ``ss`` and the result ``sig2`` are per
    window. Bitwise the per-window value: the same candidates in the same order, the same sums in
    the same order. Scratch: ``top``, ``val`` (J x m), ``acc`` (8 x m), ``cand`` (n^2 x m).

    The windows are the vectorised inner loop and the steps are branch-free: the stable
    descending insertion runs for every window, into a list only as deep as the most candidates
    of any of the m windows (at most J). While that is short (on noise at n = 3 one or two nodes
    lie beyond ``CANDIDATE`` sigma_w) it runs over all nodes; deeper (n >= 5) over each window's
    candidates alone, gathered first in node order (their count is the pass length).
    """
    nn = e.shape[0]
    n_out = int(cal[3, 1])
    g2 = cal[3, 0] * cal[3, 0]
    floor, cnt, pos = acc[0, :m], acc[1, :m], acc[2, :m]
    for j in range(m):
        floor[j] = CANDIDATE * math.sqrt(ss[j] / nn)
        cnt[j] = 0.0
    for k in range(nn):
        ek = e[k, :m]
        for j in range(m):
            cnt[j] += 1.0 if abs(ek[j] - mean[j]) > floor[j] else 0.0
    most = 0.0
    for j in range(m):
        most = max(most, cnt[j])
    depth = min(int(most), n_out)
    for q in range(depth):
        for j in range(m):
            top[q, j] = floor[j]
            val[q, j] = 0.0
    if 0 < depth <= _ROWS_DEPTH:
        for j in range(m):
            pos[j] = 1.0                                              # every node is live
        for k in range(nn):
            _insert_rows(e[k, :m], mean, pos, top, val, depth, m)
    elif depth > _ROWS_DEPTH:
        for j in range(m):
            pos[j] = 0.0
        for k in range(nn):             # branch-free gather: every node is written, candidates advance
            ek = e[k, :m]
            for j in range(m):
                v = ek[j]
                cand[int(pos[j]), j] = v
                pos[j] += 1.0 if abs(v - mean[j]) > floor[j] else 0.0
        for k in range(int(most)):
            for j in range(m):
                pos[j] = k < cnt[j]
            _insert_rows(cand[k, :m], mean, pos, top, val, depth, m)
    # the test, step j = q + 1 of all windows at once, on the sums of e and e^2 and the count of
    # the nodes kept; the same at the last rejection (j* of the module docstring) in *_out
    s1, s2k, kept, last, s1_out, s2_out, kept_out = acc[2, :m], acc[3, :m], acc[4, :m], acc[5, :m], acc[6, :m], \
        acc[7, :m], floor
    for j in range(m):
        s1[j], s2k[j], kept[j] = mean[j] * nn, ss[j] + mean[j] * mean[j] * nn, float(nn)
        last[j] = s1_out[j] = s2_out[j] = kept_out[j] = 0.0
    for q in range(depth):
        vq = val[q, :m]
        for j in range(m):
            ec, a1, a2, ak, c = vq[j], s1[j], s2k[j], kept[j], cnt[j]
            l0, o1, o2, ok = last[j], s1_out[j], s2_out[j], kept_out[j]
            mk = a1 / ak
            var_k = max(a2 / ak - mk * mk, 0.0)
            out = (q < c) & ((ec - mk) * (ec - mk) > g2 * var_k)             # R_j > G
            a1, a2, ak = a1 - ec, a2 - ec * ec, ak - 1.0
            s1[j], s2k[j], kept[j] = a1, a2, ak
            last[j] = q + 1.0 if out else l0
            s1_out[j] = a1 if out else o1
            s2_out[j] = a2 if out else o2
            kept_out[j] = ak if out else ok
    for j in range(m):
        if not (ss[j] > 0.0):
            sig2[j] = 0.0                                             # exactly planar: no scatter
        elif last[j] == 0.0:
            sig2[j] = ss[j] / nn / cal[3, 2]
        else:
            mk = s1_out[j] / kept_out[j]
            sig2[j] = max(s2_out[j] / kept_out[j] - mk * mk, 0.0) / cal[3, 2 + int(last[j])]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def calibrated_sigmas(sig2, thr, qg, quad, r_abs, cal):
    """(sigma_g^2 in (height / pixel)^2, sigma_R^2) of one window (module docstring, steps 2-4).

    ``sig2``: :func:`noise_variance`; ``thr``: the inlier threshold k sigma_w (m; inf when all
    nodes were used); ``qg``: u^T (X^T X)^-1 u (pixels^-2); ``quad``: x*^T (X^T X)^-1 x*
    (eq. 7.12); ``r_abs``: |R|.
    """
    last = C_GRID.size - 1
    if thr == math.inf:
        i, u = last, 0.0
    else:
        c = thr / math.sqrt(sig2) if sig2 > 0.0 else C_GRID[last - 1]
        i = 0
        while i < last - 2 and C_GRID[i + 1] <= c:
            i += 1
        u = min(max((c - C_GRID[i]) / (C_GRID[i + 1] - C_GRID[i]), 0.0), 1.0)
    j = min(i + 1, last)
    f = cal[0, i] + u * (cal[0, j] - cal[0, i])
    v0 = cal[1, i] + u * (cal[1, j] - cal[1, i])
    q = cal[2, i] + u * (cal[2, j] - cal[2, i])
    var_r = (1.0 + f * quad) * sig2 if r_abs * r_abs > q * q * sig2 else v0 * sig2
    return f * sig2 * qg, var_r


@numba.njit(cache=True, nogil=True, error_model="numpy")
def calibrated_sigmas_rows(sig2, thr, qg, quad, r_abs, cal, cw, iw, var_g, var_r, m):
    """:func:`calibrated_sigmas` of windows 0 .. m - 1 (the kernel's row chunks) into ``var_g``,
    ``var_r``; the same arithmetic, bitwise. The windows are the vectorised inner loop except for
    the table look-up itself (a gather): c in noise units, its interval in C_GRID by counting the
    grid points at or below it (the grid ascends, so this is the scalar search's index), then the
    interpolation. Scratch: ``cw``, ``iw`` (m).
    """
    last = C_GRID.size - 1
    for j in range(m):
        cw[j] = thr[j] / math.sqrt(sig2[j]) if sig2[j] > 0.0 else C_GRID[last - 1]
        iw[j] = 0.0
    for r in range(1, last - 1):
        cr = C_GRID[r]
        for j in range(m):
            iw[j] += 1.0 if cr <= cw[j] else 0.0
    for j in range(m):
        i = int(iw[j])
        u = min(max((cw[j] - C_GRID[i]) / (C_GRID[i + 1] - C_GRID[i]), 0.0), 1.0)
        if thr[j] == math.inf:
            i, u = last, 0.0
        k = min(i + 1, last)
        # f, V0 and Q at c, for the loop below (cw, iw, var_g hold them)
        cw[j] = cal[0, i] + u * (cal[0, k] - cal[0, i])
        iw[j] = cal[1, i] + u * (cal[1, k] - cal[1, i])
        var_g[j] = cal[2, i] + u * (cal[2, k] - cal[2, i])
    for j in range(m):
        f, v0, q, s = cw[j], iw[j], var_g[j], sig2[j]
        var_r[j] = (1.0 + f * quad[j]) * s if r_abs[j] * r_abs[j] > q * q * s else v0 * s
        var_g[j] = f * s * qg[j]
