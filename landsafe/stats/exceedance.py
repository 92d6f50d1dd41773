"""Probability of a limit-of-function exceedance and its confidence bound (eq. 6.9, 6.10).

The estimate is the weighted fraction of samples beyond the limit (eq. 6.9 read at the limit:
``side="below"`` counts y <= limit, e.g. d_stab <= 0; ``side="above"`` counts y >= limit, e.g.
a stroke reaching its limit). The one-sided upper bound is eq. 6.10,

    P_ub = P + t_{q; n-1} * sqrt(P (1 - P) / n),   q = confidence,

(the thesis's "alpha = 10 -> 95 %" of 6.1 is this one-sided q). With unequal weights the
number of samples N overstates the information; Kish's effective sample size
ESS = (sum w)^2 / sum w^2 is reported too, and by default the bound uses the smaller of the
two (SPEC-INDEX reading).

Bound rule (SPEC-INDEX "6.10 with weighted samples"): eq. 6.10 collapses to P_ub = P when no
(or every) sample exceeds the limit, and under-covers when few do. The reported upper bound is

    upper_bound = max(eq. 6.10, Clopper-Pearson upper bound),

both on the same sample size n_b (N, ESS or the smaller) and confidence c. The exact binomial
(Clopper-Pearson) one-sided bound with k = P n_b exceedances is the c-quantile of
Beta(k + 1, n_b - k); at k = 0 it is 1 - (1 - c)^(1/n_b) (about 3 / n_b at 95 %), so a limit
that was never exceeded still has a positive bound. Where exceedances are many the two agree
closely and eq. 6.10 (the thesis) is kept whenever it is the larger.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Literal

import numpy as np
from scipy import stats

from landsafe.stats.weighted_ecdf import check_weights

__all__ = ["Exceedance", "clopper_pearson_upper", "exceedance_probability", "kish_ess", "wald_t_bound"]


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


@dataclass(frozen=True)
class Exceedance:
    """Result of :func:`exceedance_probability`; all probabilities in [0, 1]."""

    estimate: float
    upper_bound: float
    """max(upper_bound_wald, upper_bound_clopper_pearson): the bound used downstream (module doc)."""
    upper_bound_wald: float
    """Eq. 6.10 on the bound's sample size n_b."""
    upper_bound_n: float
    """Eq. 6.10 on N."""
    upper_bound_ess: float
    """Eq. 6.10 on Kish's ESS."""
    upper_bound_clopper_pearson: float
    """Exact binomial upper bound on n_b."""
    bound_basis: str
    bound_binding: str
    """Which term sets upper_bound: "wald" (eq. 6.10) or "clopper_pearson"."""
    n_exceeding: int
    """Number of samples beyond the limit (failed runs included when counted as exceedances)."""
    n: int
    ess: float
    n_missing: int
    unweighted_estimate: float
    limit: float
    side: str
    confidence: float
    t_quantile: float

    def to_dict(self) -> dict:
        return asdict(self)


def exceedance_probability(values, weights=None, limit: float = 0.0, side: Literal["below", "above"] = "below",
                           confidence: float = 0.95, missing: Literal["exceeded", "omit"] = "exceeded",
                           sample_size: Literal["conservative", "n", "ess"] = "conservative") -> Exceedance:
    """P(Y beyond ``limit``) from weighted samples, with the eq. 6.10 upper bound.

    NaN values (failed runs) are counted as exceedances (``missing="exceeded"``, conservative)
    or left out (``"omit"``). Zero weights are allowed (the samples count in N, not in P).
    """
    if side not in ("below", "above"):
        raise ValueError(f"side must be 'below' or 'above', got {side!r}")
    if missing not in ("exceeded", "omit"):
        raise ValueError(f"missing must be 'exceeded' or 'omit', got {missing!r}")
    if sample_size not in ("conservative", "n", "ess"):
        raise ValueError(f"sample_size must be 'conservative', 'n' or 'ess', got {sample_size!r}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must lie in (0, 1), got {confidence!r}")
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
    beyond = beyond | nan
    total = float(w.sum())
    if not total > 0:
        raise ValueError("exceedance_probability needs a positive total weight (all weights zero or no samples)")
    p = float(np.clip(np.sum(w[beyond]) / total, 0.0, 1.0))
    n, ess = int(y.size), kish_ess(w)
    ub_n, ub_ess = wald_t_bound(p, n, confidence), wald_t_bound(p, ess, confidence)
    if sample_size == "n":
        basis, n_bound = "n", n
    elif sample_size == "ess":
        basis, n_bound = "ess", ess
    else:
        basis, n_bound = ("ess", ess) if ess < n else ("n", n)
    wald = ub_ess if basis == "ess" else ub_n
    exact = clopper_pearson_upper(p, n_bound, confidence)
    return Exceedance(
        estimate=p, upper_bound=max(wald, exact), upper_bound_wald=wald, upper_bound_n=ub_n, upper_bound_ess=ub_ess,
        upper_bound_clopper_pearson=exact, bound_basis=basis,
        bound_binding="wald" if wald >= exact else "clopper_pearson", n_exceeding=int(beyond.sum()),
        n=n, ess=ess, n_missing=n_missing, unweighted_estimate=float(np.mean(beyond)) if n else float("nan"),
        limit=float(limit), side=side, confidence=float(confidence),
        t_quantile=float(stats.t.ppf(confidence, n_bound - 1.0)) if n_bound >= 2 else float("nan"))
