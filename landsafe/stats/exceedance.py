"""Probability of a limit-of-function exceedance and its confidence bound (eq. 6.9, 6.10).

The estimate is the weighted fraction of samples beyond the limit (eq. 6.9 read at the limit:
``side="below"`` counts y <= limit, e.g. d_stab <= 0; ``side="above"`` counts y >= limit, e.g.
a stroke reaching its limit), with importance weights w_i = p(x_i) / q(x_i)
(``landsafe.stats.weights``): P = sum_i w~_i 1_i, w~_i = w_i / sum_j w_j.

Bound (SPEC-INDEX "6.2 sampling and 6.10 bounds", the default ``sample_size="event"``; c the
confidence, N the number of touchdowns):

- with failures (P > 0): Clopper-Pearson on the event's own effective sample size
  (Korn & Graubard 1998),

      n* = min(N, P (1 - P) / sum_i w~_i^2 (1_i - P)^2),   x* = P n*,
      P_ub,B = Beta^-1(c; x* + 1, n* - x*);

  n* is the size of a simple random sample with the variance of the weighted estimate of this
  event: it exceeds Kish's ESS for events in the tail of p where the weights are small.
- with none (P = 0): P_ub,B = w_max (1 - (1 - c)^(1/N)), w_max = sup_B p / q
  (``weights.max_weight``). For any region F with no touchdown in it, P_q(F) <= 1 - (1-c)^(1/N)
  at confidence c (the exact binomial bound on the N draws from q), and P_p(F) <= w_max P_q(F).
  The bound holds for every failure region, also one at the weights' peak, where
  1 - (1-c)^(1/ESS) does not (the test ``test_zero_failure_bound_at_the_weights_peak``).

Every upper bound adds the GNC mass outside the box, m_out (P_p(F) <= P_{p|B}(F) + m_out):
``upper_bound = min(1, P_ub,B + m_out)``; ``upper_bound_in_box`` is P_ub,B.

For thesis comparisons ``sample_size="n"`` is the thesis's eq. 6.10 on N,

    P_ub,B = P + t_{c; N-1} sqrt(P (1 - P) / N)

(the thesis's "alpha = 10 -> 95 %" of 6.1 is this one-sided c), kept with the exact binomial
bound on N where eq. 6.10 collapses (P = 0, or few exceedances): max(eq. 6.10, Clopper-Pearson
on N). ``sample_size="ess"`` is the same on Kish's ESS = (sum w)^2 / sum w^2 (the earlier
reading, kept for comparison; its zero-failure bound is not a guaranteed bound).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Literal

import numpy as np
from scipy import stats

from landsafe.stats.weighted_ecdf import check_weights

__all__ = ["BOUND_SAMPLE_SIZES", "Exceedance", "clopper_pearson_upper", "event_bound", "event_effective_size",
           "exceedance_probability", "kish_ess", "wald_t_bound", "zero_failure_bound"]

#: ``statistics.bound_sample_size`` values (module doc).
BOUND_SAMPLE_SIZES = ("event", "n", "ess")


def kish_ess(weights) -> float:
    """Kish's effective sample size (sum w)^2 / sum w^2 (0 for all-zero weights)."""
    w = np.asarray(weights, dtype=float)
    s2 = float(np.sum(w * w))
    return float(np.sum(w)) ** 2 / s2 if s2 > 0 else 0.0


def wald_t_bound(p: float, n: float, confidence: float) -> float:
    """Eq. 6.10: p + t_{confidence; n-1} sqrt(p(1-p)/n), clipped to 1; 1 if n < 2 (no information)."""
    if n < 2:
        return 1.0
    t = stats.t.ppf(confidence, n - 1.0)
    return float(min(1.0, p + t * np.sqrt(p * (1.0 - p) / n)))


def clopper_pearson_upper(p: float, n: float, confidence: float) -> float:
    """One-sided exact binomial upper bound for a fraction ``p`` of ``n`` samples (k = p n).

    The ``confidence`` quantile of Beta(k + 1, n - k); 1 - (1 - c)^(1/n) at k = 0; 1 if k >= n or
    n <= 0. ``n`` may be an effective (non-integer) sample size.
    """
    if n <= 0:
        return 1.0
    k = p * n
    if k >= n:
        return 1.0
    if k == 0.0:  # closed form, exact where the Beta quantile would round
        return float(-np.expm1(np.log1p(-confidence) / n))
    return float(stats.beta.ppf(confidence, k + 1.0, n - k))


def event_effective_size(indicator, weights=None) -> float:
    """Korn-Graubard effective size of an event, n* = min(N, P(1-P) / sum w~_i^2 (1_i - P)^2).

    Parameters
    ----------
    indicator : array of bool
        1_i, True where touchdown i is in the event.
    weights : array, optional
        Importance weights w_i >= 0 (equal when None: then n* = N).

    Returns
    -------
    float
        n* (dimensionless); N when P is 0 or 1 (the variance estimate is then 0).
    """
    hit = np.asarray(indicator, dtype=bool).ravel()
    _, w = check_weights(hit.astype(float), weights)
    n = hit.size
    total = float(w.sum())
    if n == 0 or not total > 0:
        return 0.0
    wn = w / total
    p = float(np.sum(wn[hit]))
    var = float(np.sum(wn * wn * (hit - p) ** 2))
    if not (0.0 < p < 1.0) or not var > 0:
        return float(n)
    return float(min(n, p * (1.0 - p) / var))


def zero_failure_bound(n: int, confidence: float, w_max: float = 1.0) -> float:
    """w_max (1 - (1 - c)^(1/N)), at most 1: the bound of an event no touchdown of N fell in (module doc)."""
    if n <= 0:
        return 1.0
    return float(min(1.0, w_max * -np.expm1(np.log1p(-confidence) / n)))


@dataclass(frozen=True)
class Exceedance:
    """Result of :func:`event_bound` / :func:`exceedance_probability`; probabilities in [0, 1]."""

    estimate: float
    """P = sum w~_i 1_i (eq. 6.9 at the limit), of the GNC law cut to the sampling box."""
    upper_bound: float
    """upper_bound_in_box + outside_mass, at most 1: the bound used downstream (module doc)."""
    upper_bound_in_box: float
    """The one-sided bound of P itself (rule ``bound_rule``)."""
    outside_mass: float
    """GNC mass outside the sampling box, added to the bound."""
    bound_basis: str
    """``statistics.bound_sample_size``: event (default), n (thesis) or ess."""
    bound_rule: str
    """zero_failure_w_max | clopper_pearson_event | eq_6_10 | clopper_pearson (module doc)."""
    bound_sample_size: float
    """The sample size the bound used: n*, N or ESS (N for the zero-failure rule)."""
    n_star: float
    """Korn-Graubard effective size of this event."""
    w_max: float
    """sup p / q used by the zero-failure rule (nan when not given)."""
    upper_bound_wald: float
    """Eq. 6.10 on the basis's size (for reference; collapses to P at P = 0)."""
    n_exceeding: int
    """Number of samples beyond the limit (failed runs included when counted as exceedances)."""
    n: int
    ess: float
    n_missing: int
    unweighted_estimate: float
    limit: float
    side: str
    confidence: float

    def to_dict(self) -> dict:
        return asdict(self)


def event_bound(indicator, weights=None, confidence: float = 0.95, w_max: float | None = None,
                outside_mass: float = 0.0, sample_size: Literal["event", "n", "ess"] = "event",
                n_missing: int = 0, limit: float = float("nan"), side: str = "") -> Exceedance:
    """Estimate and one-sided upper bound of the probability of any event over the touchdowns.

    Parameters
    ----------
    indicator : array of bool
        1_i per touchdown (a failure mode, or "any failure").
    weights : array, optional
        w_i = p / q per touchdown (``weights.sample_weights``); None for draws from p itself.
    confidence : float
        c of the bound.
    w_max : float, optional
        sup over the box of p / q (``weights.max_weight``); 1 when ``weights`` is None. Needed for
        the zero-failure rule of ``sample_size="event"`` (never the largest sampled weight).
    outside_mass : float
        GNC mass outside the sampling box, added to the bound.
    sample_size : {"event", "n", "ess"}
        Bound rule (module doc).
    n_missing, limit, side
        Recorded only.

    Returns
    -------
    Exceedance
    """
    if sample_size not in BOUND_SAMPLE_SIZES:
        raise ValueError(f"sample_size (statistics.bound_sample_size) must be one of {BOUND_SAMPLE_SIZES}, "
                         f"got {sample_size!r}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must lie in (0, 1), got {confidence!r}")
    if not 0.0 <= outside_mass <= 1.0:
        raise ValueError(f"outside_mass must lie in [0, 1], got {outside_mass!r}")
    hit = np.asarray(indicator, dtype=bool).ravel()
    _, w = check_weights(hit.astype(float), weights)
    if weights is None:
        w_max = 1.0 if w_max is None else w_max
    total = float(w.sum())
    if not total > 0:
        raise ValueError("the bound needs a positive total weight (all weights zero or no samples)")
    p = float(np.clip(np.sum(w[hit]) / total, 0.0, 1.0))
    n, ess = int(hit.size), kish_ess(w)
    n_star = event_effective_size(hit, w)
    size = {"event": n_star, "n": float(n), "ess": ess}[sample_size]
    wald = wald_t_bound(p, size, confidence)
    if sample_size == "event":
        if p > 0.0:
            rule, in_box = "clopper_pearson_event", clopper_pearson_upper(p, n_star, confidence)
        else:
            if w_max is None:
                raise ValueError("the zero-failure bound needs w_max, the largest p / q over the sampling box "
                                 "(landsafe.stats.weights.max_weight), not the largest sampled weight")
            rule, size, in_box = "zero_failure_w_max", float(n), zero_failure_bound(n, confidence, w_max)
    else:
        exact = clopper_pearson_upper(p, size, confidence)
        rule, in_box = ("eq_6_10", wald) if wald >= exact else ("clopper_pearson", exact)
    return Exceedance(
        estimate=p, upper_bound=float(min(1.0, in_box + outside_mass)), upper_bound_in_box=float(in_box),
        outside_mass=float(outside_mass), bound_basis=sample_size, bound_rule=rule, bound_sample_size=float(size),
        n_star=n_star, w_max=float("nan") if w_max is None else float(w_max), upper_bound_wald=wald,
        n_exceeding=int(hit.sum()), n=n, ess=ess, n_missing=int(n_missing),
        unweighted_estimate=float(np.mean(hit)) if n else float("nan"), limit=float(limit), side=side,
        confidence=float(confidence))


def exceedance_probability(values, weights=None, limit: float = 0.0, side: Literal["below", "above"] = "below",
                           confidence: float = 0.95, missing: Literal["exceeded", "omit"] = "exceeded",
                           sample_size: Literal["event", "n", "ess"] = "event", w_max: float | None = None,
                           outside_mass: float = 0.0) -> Exceedance:
    """P(Y beyond ``limit``) from weighted samples with its upper bound (:func:`event_bound`).

    NaN values (failed runs) are counted as exceedances (``missing="exceeded"``, conservative)
    or left out (``"omit"``). Zero weights are allowed (the samples count in N, not in P).
    """
    if side not in ("below", "above"):
        raise ValueError(f"side must be 'below' or 'above', got {side!r}")
    if missing not in ("exceeded", "omit"):
        raise ValueError(f"missing must be 'exceeded' or 'omit', got {missing!r}")
    if not np.isfinite(limit):
        raise ValueError(f"limit must be finite, got {limit!r}")
    y, w = check_weights(values, weights)
    nan = np.isnan(y)
    if missing == "omit":
        y, w, n_missing = y[~nan], w[~nan], int(nan.sum())
        nan = np.zeros(y.shape, bool)
    else:
        n_missing = int(nan.sum())
    with np.errstate(invalid="ignore"):
        beyond = (y <= limit) if side == "below" else (y >= limit)
    return event_bound(beyond | nan, None if weights is None else w, confidence, w_max, outside_mass, sample_size,
                       n_missing, limit, side)
