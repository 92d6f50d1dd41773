"""Probability that the HDA decision picks each alternative (Annex A5, eq. (9)-(23)).

At a decision gate the flight system ranks the alternatives (cells in view and in reach) by
their score and diverts to the best one. With error-free maps this is the greedy rule, eq. (9).
With sensor errors every score is a random number, uniform on ``[s_i - eps, s_i + eps]``
(Annex A5 after eq. (10); ``eps`` from :func:`landsafe.dispersion.score.score_error`), and the
decision is the alternative with the largest *realised* score. Its probability is

    P(a_i) = integral f_i(x) prod_{k != i} F_k(x) dx                                 (A5 eq. 15)

(SPEC-INDEX reading: the thesis enumerates O(2^lambda) terms of a matrix Q; the integral of
the piecewise-polynomial product gives the same numbers in polynomial time).

Normalised variables used throughout: sort the candidates by descending score, ``s_1`` the
best; ``c_k = (s_1 - s_k) / (2 eps)`` in [0, 1] (the offset of a_k's lower bound below a_1's,
in units of the common range ``2 eps``); ``t = (x - (s_1 - eps)) / (2 eps)`` in [0, 1]. Then
``F_k = min(1, t + c_k)`` on [0, 1], ``f_i dx = dt`` for ``t < tau_i = 1 - c_i``, and

    P(a_i) = integral_0^{tau_i} G(t) / (t + c_i) dt,   G(t) = prod_k min(1, t + c_k).

Alternatives with ``c_k > 1`` (upper bound below the best one's lower bound) have probability 0
and are pruned (A5, text after eq. (11)); ``lambda`` counts the rest. The thesis's interval
``I_j`` of Fig. 5 is ``tau_{j+1} <= t <= tau_j`` (``tau_{lambda+1} = 0``): on it exactly the
factors k <= j are linear, so ``G`` is a polynomial of degree j there.

Methods (``DispersionConfig.decision_method``):

* ``greedy``: eq. (9), argmax with the tie rule of :mod:`landsafe.dispersion.transition_matrix`.
* ``exact``: :func:`exact_probabilities`, the integral above evaluated to double precision in
  O(lambda) work in all - a bounded number of operations per alternative (power-sum
  expansion of log G, see the function).
* ``approximate``: eq. (16)-(19), (17) - the thesis's binomial order-of-magnitude estimate.
* ``hybrid``: eq. (22)-(23) - exact Q for the first ``lambda_break`` alternatives, the
  remainder distributed like the approximation.
"""

from __future__ import annotations

import math

import numba
import numpy as np

METHODS = ("greedy", "exact", "approximate", "hybrid")

# Total probability the exact method may drop at the low end of t (see exact_probabilities).
TRUNCATION_MASS = 1e-18
# t-segments [q * top, top], q = 4/5, expanded about t0 = 9/10 top with radius r = top/10: every
# expansion ratio r / (t0 + c) is <= 1/9, so 18 terms leave a relative tail below
# lambda * 9**-19 / 19 (1.4e-19 for lambda = 3600) in log G and 9**-19 in 1/(t + c).
_SEGMENT_RATIO = 4.0 / 5.0
_N_SERIES = 18
_MAX_SEGMENTS = 230  # t >= (4/5)**230 ~ 5e-23: below TRUNCATION_MASS since G(t) <= t
_GL = {m: np.polynomial.legendre.leggauss(m) for m in (2, 4, 6, 8)}


def candidates(scores: np.ndarray, eps: float) -> np.ndarray:
    """Indices of the alternatives that can be the maximum, best first (A5 text after eq. 11).

    An alternative whose upper bound ``s + eps`` is below the best one's lower bound
    ``s_max - eps`` stays inferior whatever the errors are; ties keep the input order.
    NaN scores (no hazard data) are never candidates.
    """
    scores = np.asarray(scores, dtype=float)
    valid = np.flatnonzero(np.isfinite(scores))
    if valid.size == 0:
        return valid
    best = scores[valid].max()
    keep = valid[scores[valid] >= best - 2.0 * eps]
    order = np.argsort(-scores[keep], kind="stable")
    return keep[order]


def normalised_offsets(sorted_scores: np.ndarray, eps: float) -> np.ndarray:
    """``c_k = (s_1 - s_k) / (2 eps)`` of candidates sorted best first (module docstring)."""
    s = np.asarray(sorted_scores, dtype=float)
    return np.clip((s[0] - s) / (2.0 * eps), 0.0, 1.0)


# --------------------------------------------------------------------------------------------
# exact method
# --------------------------------------------------------------------------------------------

@numba.njit(cache=True)
def _series_logg(delta, a0, s_tilde):
    """log G at ``t = t0 + r * delta`` from the scaled power sums of the active factors."""
    acc = 0.0
    for n in range(s_tilde.size, 0, -1):
        sign = 1.0 if n % 2 == 1 else -1.0
        acc = acc * delta + sign * s_tilde[n - 1] / n
    return a0 + acc * delta


@numba.njit(cache=True)
def _series_dlogg(delta, r, s_tilde):
    """d log G / dt at ``t = t0 + r * delta`` (same expansion)."""
    acc = 0.0
    for n in range(s_tilde.size, 0, -1):
        sign = 1.0 if n % 2 == 1 else -1.0
        acc = acc * delta + sign * s_tilde[n - 1]
    return acc / r


@numba.njit(cache=True)
def _add_compensated(total, comp, value):
    """Neumaier summation step: returns the new (sum, compensation)."""
    t = total + value
    if abs(total) >= abs(value):
        comp += (total - t) + value
    else:
        comp += (value - t) + total
    return t, comp


@numba.njit(cache=True)
def _add_factor(a0, a0_c, s_tilde, s_comp, t0, r, ck):
    """Add factor (t + ck) to the compensated sums about ``t0``: log(t0 + ck) to ``a0`` and the
    powers (r / (t0 + ck))^n to ``s_tilde`` (in place). Returns the new (a0, a0_c)."""
    a0, a0_c = _add_compensated(a0, a0_c, math.log(t0 + ck))
    q = r / (t0 + ck)
    p = q
    for n in range(s_tilde.size):
        s_tilde[n], s_comp[n] = _add_compensated(s_tilde[n], s_comp[n], p)
        p *= q
    return a0, a0_c


@numba.njit(cache=True)
def _exact_kernel(c, lam, low_limit, out, work_c, work_mom, gl2x, gl2w, gl4x, gl4w, gl6x, gl6w, gl8x, gl8w,
                  n_series, tol, seg_ratio):
    """Exact max-probabilities of ``lam`` alternatives from the best ``m = c.size`` of their
    offsets ``c`` (ascending, c[0] = 0); writes ``out[:m]``.

    ``c`` may be a prefix (m < lam) that holds every offset with ``1 - c > low_limit``: the
    sweep never needs the others if it stops above ``low_limit`` (then their probability is
    0 and the numbers are those of the full list). ``lam`` enters the stopping bound.
    ``work_c`` (m x (n_series+1)) and ``work_mom`` (n_seg_max x (n_series+1)) are scratch.
    Returns the number of t-segments swept, or -1 if the sweep went below ``low_limit``
    before stopping (the caller then passes the full list).
    """
    m_c = c.size
    if lam == 1:
        out[0] = 1.0
        return 0
    ns = n_series
    seg_of = np.full(m_c, -1, dtype=np.int64)
    s_tilde = np.zeros(ns)
    s_comp = np.zeros(ns)
    s_sum = np.zeros(ns)
    a0_sum = 0.0
    cum = np.zeros(ns + 1)
    node_d = np.empty(8)  # (t - t0) / r at the Gauss nodes of one piece (at most 8)
    node_p = np.empty(8)
    n_active = 0
    n_seg_max = work_mom.shape[0]
    stopped = False
    seg = 0
    while seg < n_seg_max and not stopped:
        top = seg_ratio ** seg
        low = seg_ratio * top
        r = 0.5 * (top - low)
        t0 = low + r
        # power sums of the active factors about this segment's centre; compensated sums,
        # since thousands of equal terms would otherwise cost ~1e-12 in log G
        a0 = 0.0
        a0_c = 0.0
        for n in range(ns):
            s_tilde[n] = 0.0
            s_comp[n] = 0.0
        for k in range(n_active):
            a0, a0_c = _add_factor(a0, a0_c, s_tilde, s_comp, t0, r, c[k])
        for n in range(ns):
            s_sum[n] = s_tilde[n] + s_comp[n]
        a0_sum = a0 + a0_c
        for n in range(ns + 1):
            cum[n] = 0.0
        t_cur = top
        while t_cur > low:
            # factors whose breakpoint tau_k = 1 - c_k is at or above t_cur are linear below it
            while n_active < m_c and 1.0 - c[n_active] >= t_cur:
                k = n_active
                seg_of[k] = seg
                for n in range(ns + 1):
                    work_c[k, n] = cum[n]
                a0, a0_c = _add_factor(a0, a0_c, s_tilde, s_comp, t0, r, c[k])
                n_active += 1
                for n in range(ns):
                    s_sum[n] = s_tilde[n] + s_comp[n]
                a0_sum = a0 + a0_c
            if n_active == m_c < lam and low < low_limit:
                # the next breakpoint 1 - c (<= low_limit) may lie in this segment: not in the
                # prefix; otherwise it lies below ``low`` and the full list would do the same
                return -1
            t_end = low
            if n_active < m_c and 1.0 - c[n_active] > low:
                t_end = 1.0 - c[n_active]
            h_total = t_cur - t_end
            if h_total > 0.0:
                # split so that G and 1/(t + c) are resolved by a low-order Gauss rule
                z1 = h_total * _series_dlogg((t_end - t0) / r, r, s_sum)
                z2 = h_total / t_end
                if z1 <= 1.2e-3 and z2 <= 2.2e-4:
                    n_sub = 1
                    gx = gl2x
                    gw = gl2w
                elif z1 <= 0.096 and z2 <= 0.03:
                    n_sub = 1
                    gx = gl4x
                    gw = gl4w
                elif z1 <= 0.74 and z2 <= 0.077:
                    n_sub = 1
                    gx = gl6x
                    gw = gl6w
                else:
                    n_sub = int(math.ceil(max(z1 / 2.0, z2 / 0.25)))
                    gx = gl8x
                    gw = gl8w
                h = h_total / n_sub
                n_q = gx.size
                for sub in range(n_sub):
                    hi = t_cur - sub * h
                    mid = hi - 0.5 * h
                    # the nodes side by side: their Horner and moment chains are independent,
                    # so the loops pipeline (same operations in the same order per node)
                    for q_i in range(n_q):
                        node_d[q_i] = (mid + 0.5 * h * gx[q_i] - t0) / r
                        node_p[q_i] = 0.0
                    for n in range(ns, 0, -1):
                        coef = (1.0 if n % 2 == 1 else -1.0) * s_sum[n - 1] / n
                        for q_i in range(n_q):
                            node_p[q_i] = node_p[q_i] * node_d[q_i] + coef
                    for q_i in range(n_q):
                        node_p[q_i] = math.exp(a0_sum + node_p[q_i] * node_d[q_i]) * 0.5 * h * gw[q_i]
                    for n in range(ns + 1):
                        for q_i in range(n_q):
                            cum[n] += node_p[q_i]
                            node_p[q_i] *= -node_d[q_i]
            t_cur = t_end
            # all that is left below t_cur is bounded by lam * G(t_cur) (see docstring)
            g_end = math.exp(_series_logg((t_cur - t0) / r, a0_sum, s_sum))
            if lam * g_end < tol:
                stopped = True
                break
        for n in range(ns + 1):
            work_mom[seg, n] = cum[n]
        seg += 1
    n_seg = seg
    for i in range(m_c):
        out[i] = 0.0
        s0 = seg_of[i]
        if s0 < 0:
            continue
        for s in range(s0, n_seg):
            top = seg_ratio ** s
            r = 0.5 * (top - seg_ratio * top)
            t0 = top - r
            rho = r / (t0 + c[i])
            acc = 0.0
            p = 1.0
            for n in range(ns + 1):
                m = work_mom[s, n]
                if s == s0:
                    m -= work_c[i, n]
                acc += p * m
                p *= rho
            out[i] += acc / (t0 + c[i])
    return n_seg


def exact_probabilities(c: np.ndarray) -> np.ndarray:
    """P(a_i is the maximum) for normalised offsets ``c`` (ascending, ``c[0] = 0``, <= 1).

    Algorithm (exact to double precision; O(lambda) work in all, i.e. a bounded number of
    operations per alternative):

    * t is swept downward through geometric segments ``[(4/5)^(s+1), (4/5)^s]``; on each,
      ``log G = sum_active log(t + c_k)`` is expanded about the segment centre ``t0`` as a
      power series in ``(t - t0)``, whose coefficients are power sums over the active factors
      updated in O(1) per alternative (ratio ``|t - t0| / (t0 + c_k) <= 1/9``, 18 terms).
    * ``G`` is integrated by Gauss-Legendre on the pieces between breakpoints ``tau_k``, each
      split until G and ``1/(t + c)`` vary little over it (2, 4, 6 or 8 nodes, chosen from the
      Gauss error constant so that the relative error per piece stays near 1e-17).
    * ``1/(t + c_i)`` is expanded about the same centre, so every P(a_i) is a short sum of
      moments ``integral (t - t0)^n G dt`` accumulated during the sweep.
    * The sweep stops once ``lambda * G(t) < TRUNCATION_MASS``: every remaining contribution
      to P(a_i) is at most ``G(t)`` because ``prod_{k != i} F_k`` increases with t and
      ``F_i >= F_1 = t``; alternatives whose interval starts below that t get 0.
    """
    c = np.ascontiguousarray(c, dtype=float)
    if c.ndim != 1 or c.size == 0:
        raise ValueError("exact_probabilities: c must be a non-empty 1-D array")
    if c[0] != 0.0 or np.any(np.diff(c) < 0) or c[-1] > 1.0:
        raise ValueError("exact_probabilities: c must ascend from 0 and stay <= 1")
    out = np.empty(c.size)
    work_c = np.empty((c.size, _N_SERIES + 1))
    work_mom = np.empty((_MAX_SEGMENTS, _N_SERIES + 1))
    _exact_kernel(c, c.size, 0.0, out, work_c, work_mom, *_GL[2], *_GL[4], *_GL[6], *_GL[8],
                  _N_SERIES, TRUNCATION_MASS, _SEGMENT_RATIO)
    return out


# --------------------------------------------------------------------------------------------
# the thesis's Q and M matrices
# --------------------------------------------------------------------------------------------

def _breakpoints(c: np.ndarray) -> np.ndarray:
    """``tau_1 .. tau_lambda, tau_{lambda+1} = 0``: the bounds of the thesis's intervals I_j."""
    return np.append(1.0 - c, 0.0)


def q_matrix(c: np.ndarray, size: int | None = None) -> np.ndarray:
    """The thesis's matrix Q (Fig. 6): ``q_ij`` = P(a_i is drawn from I_j and is the maximum).

    ``q_ij = integral_{I_j} prod_{k <= j, k != i} (t + c_k) dt`` for j >= i, a polynomial of
    degree j - 1 integrated exactly by a ceil(j/2)-point Gauss-Legendre rule. Row sums are
    P_exact (eq. 15). ``size`` limits the computation to the leading ``size x size`` block
    (Q_partial of eq. 22). Cost O(size^3): a reference and the hybrid's exact part.
    """
    c = np.asarray(c, dtype=float)
    lam = c.size
    size = lam if size is None else min(int(size), lam)
    tau = _breakpoints(c)
    q = np.zeros((size, size))
    for j in range(1, size + 1):  # 1-based interval index
        lo, hi = tau[j], tau[j - 1]
        if hi <= lo:
            continue
        x, w = np.polynomial.legendre.leggauss(max(1, math.ceil(j / 2)))
        t = 0.5 * (hi + lo) + 0.5 * (hi - lo) * x
        w = 0.5 * (hi - lo) * w
        factors = t[:, None] + c[None, :j]  # (nodes, j), each in (0, 1]
        ones = np.ones((t.size, 1))
        prefix = np.cumprod(np.hstack([ones, factors[:, :-1]]), axis=1)
        suffix = np.cumprod(np.hstack([ones, factors[:, :0:-1]]), axis=1)[:, ::-1]
        q[:j, j - 1] = w @ (prefix * suffix)
    return q


def _binomial_term(j: int, p_in: float, p_tilde: np.ndarray) -> np.ndarray:
    """``(1/j) sum_{v=1}^{j} C(j,v) p_in^v p_tilde^(j-v)`` (eq. 16), summed in closed form.

    By the binomial theorem the sum equals ``(p_in + p_tilde)^j - p_tilde^j``, which is what
    the recursion of eq. (18)-(19) accumulates; evaluated in logarithms so that neither the
    binomial coefficients nor the powers over- or underflow. ``p_tilde`` may be an array.
    """
    p_tilde = np.asarray(p_tilde, dtype=float)
    if p_in <= 0.0:
        return np.zeros_like(p_tilde)
    out = np.full(p_tilde.shape, math.exp(j * math.log(p_in)) / j)
    pos = p_tilde > 0.0
    if pos.any():
        x = j * np.log1p(p_in / p_tilde[pos])
        log_expm1 = x + np.log(-np.expm1(-x))
        out[pos] = np.exp(j * np.log(p_tilde[pos]) + log_expm1) / j
    return out


def approximation_matrix(c: np.ndarray) -> np.ndarray:
    """The thesis's order-of-magnitude matrix M (eq. 16-19).

    ``P(a_i in I_j)`` (eq. 12) is the interval width ``tau_j - tau_{j+1}`` for every i <= j;
    the probabilities ``P(a_k not in I_j) = tau_{j+1} + c_k`` (eq. 13) of the other active
    alternatives k <= j, k != i are replaced by their geometric mean ``P~`` (reading: the
    thesis's "geometric mean of the set {P(a_i not in I_j)}" taken over the alternatives that
    share interval j with a_i, so that eq. 16 is exact whenever they are equal, e.g. lambda <= 2).
    Cost O(lambda^2).
    """
    c = np.asarray(c, dtype=float)
    lam = c.size
    tau = _breakpoints(c)
    m = np.zeros((lam, lam))
    m[0, 0] = tau[0] - tau[1]  # j = 1: a_1 alone, no other alternative to average
    for j in range(2, lam + 1):
        below = tau[j] + c[:j]
        zero = below <= 0.0
        logs = np.log(np.where(zero, 1.0, below))
        others_zero = int(zero.sum()) - zero  # zeros among the other alternatives, per i
        p_tilde = np.where(others_zero > 0, 0.0, np.exp((logs.sum() - logs) / (j - 1)))
        m[:j, j - 1] = _binomial_term(j, tau[j - 1] - tau[j], p_tilde)
    return m


def approximate_probabilities(c: np.ndarray) -> np.ndarray:
    """Eq. (17): row sums of M normalised by the sum of all its elements."""
    m = approximation_matrix(c)
    return m.sum(axis=1) / m.sum()


def hybrid_probabilities(c: np.ndarray, lambda_break: int) -> np.ndarray:
    """Eq. (22)-(23): exact Q for the leading ``lambda_break`` block, residual spread like M.

    Reading of M' (eq. 23): M with its leading ``lambda_break x lambda_break`` block set to
    zero, i.e. every element that Q_partial does not cover.
    """
    c = np.asarray(c, dtype=float)
    lam = c.size
    if lambda_break < 1:
        raise ValueError(f"hybrid_probabilities: lambda_break must be >= 1 (got {lambda_break})")
    if lambda_break >= lam:
        return q_matrix(c).sum(axis=1)
    q_partial = q_matrix(c, lambda_break)
    residual = 1.0 - q_partial.sum()  # eq. 22
    m = approximation_matrix(c)
    m[:lambda_break, :lambda_break] = 0.0
    p = residual * m.sum(axis=1) / m.sum()  # eq. 23, row sums
    p[:lambda_break] += q_partial.sum(axis=1)
    return p


def magnitude_index(mu: float, lam: int) -> int:
    """Eq. (20): the list position from which P(a_i) is expected below ``10**mu``."""
    return math.ceil(math.sqrt(mu / math.log10(1.0 - 1.0 / lam)))


def accuracy_index(mu: float, lam: int) -> int:
    """Eq. (21): how many alternatives must be exact for an accuracy of ``10**mu``."""
    return math.ceil((mu / math.log10(1.0 - 1.0 / lam ** 2)) ** (1.0 / 3.0))


def decision_probabilities(scores: np.ndarray, eps: float, method: str = "exact",
                           lambda_break: int = 10) -> tuple[np.ndarray, np.ndarray]:
    """(indices, probabilities) of the alternatives a stochastic decision may pick.

    ``scores``: one column of the Global Score Matrix (NaN = not an alternative); ``eps > 0``:
    the score's error half-width; ``method``: ``exact``, ``approximate`` or ``hybrid``
    (greedy decisions, eq. 9, are made by the transition matrix with its tie rule).
    Alternatives with zero probability are left out.
    """
    if method not in METHODS[1:]:
        raise ValueError(f"stochastic decision method {method!r} unknown; choose one of {METHODS[1:]}")
    if not (eps > 0 and math.isfinite(eps)):
        raise ValueError(f"score error half-width must be finite and > 0 (got {eps})")
    scores = np.asarray(scores, dtype=float)
    idx = candidates(scores, eps)
    if idx.size == 0:
        return idx, np.empty(0)
    c = normalised_offsets(scores[idx], eps)
    if method == "exact":
        p = exact_probabilities(c)
    elif method == "approximate":
        p = approximate_probabilities(c)
    else:
        p = hybrid_probabilities(c, lambda_break)
    keep = p > 0.0
    return idx[keep], p[keep]
