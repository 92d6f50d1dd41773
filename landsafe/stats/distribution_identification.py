"""Identification of a parametric distribution by QQ regression (thesis 6.3.1, eq. 6.18-6.20).

For each candidate the observed values y_i (or ln y_i) are paired with the transformed
probabilities of the weighted ECDF (eq. 6.9); a straight line means the candidate fits, its
Pearson correlation coefficient is the goodness of fit (Table 6-2) and the least-squares line
gives the parameters:

* normal (6.18):     <y; Phi^-1(F)>,           Phi^-1(F) = y/sigma - mu/sigma
* lognormal (6.19):  <ln y; Phi^-1(F)>,        Phi^-1(F) = ln(y)/sigma - mu_L/sigma
* Weibull (6.20):    <ln y; ln(-ln(1-F))>,     ln(-ln(1-F)) = tau ln(y) + ln(lambda)
* exponential:       the Weibull with tau = 1 (6.20). Reading: with tau fixed, its QQ plot is
  <y; -ln(1-F)>, a line through the origin of slope lambda; r is that plot's correlation.

Readings: F at a distinct value is the Hazen midpoint of its ECDF step (F - p/2), so the
largest value does not map to infinity; samples of zero weight carry no probability and are
not plotted. Domain check of 6.3.1: lognormal, Weibull and exponential need y > 0 (otherwise
status ``"domain_error"``); a candidate whose domain does not match the measure's physical
``support`` (e.g. the normal for a stroke >= 0) is fitted but not selected as ``best``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from scipy import stats

from landsafe.stats.weighted_ecdf import weighted_ecdf

__all__ = ["CANDIDATES", "CandidateFit", "DistributionIdentification", "identify_distribution"]

CANDIDATES = ("normal", "lognormal", "weibull", "exponential")
_POSITIVE_ONLY = frozenset({"lognormal", "weibull", "exponential"})


@dataclass(frozen=True)
class CandidateFit:
    """One candidate: ``status`` "ok" or why not, QQ coordinates, r and the regression estimates."""

    name: str
    status: str
    reason: str = ""
    domain_match: bool = False
    r: float = float("nan")
    params: dict = field(default_factory=dict)
    qq_x: np.ndarray = field(default_factory=lambda: np.empty(0))
    qq_y: np.ndarray = field(default_factory=lambda: np.empty(0))

    def frozen(self):
        """The fitted scipy distribution (None unless status is "ok")."""
        if self.status != "ok":
            return None
        p = self.params
        if self.name == "normal":
            return stats.norm(loc=p["mu"], scale=p["sigma"])
        if self.name == "lognormal":
            return stats.lognorm(s=p["sigma"], scale=np.exp(p["mu_L"]))
        if self.name == "weibull":
            return stats.weibull_min(c=p["tau"], scale=p["scale"])
        return stats.expon(scale=1.0 / p["lambda"])

    def to_dict(self, with_qq: bool = False) -> dict:
        out = {"status": self.status, "reason": self.reason, "domain_match": self.domain_match,
               "r": self.r, "params": dict(self.params)}
        if with_qq:
            out["qq"] = {"x": self.qq_x.tolist(), "y": self.qq_y.tolist()}
        return out


@dataclass(frozen=True)
class DistributionIdentification:
    """All candidates and the best one (highest r among "ok" candidates matching the domain)."""

    candidates: dict[str, CandidateFit]
    best: str | None
    n: int

    def to_dict(self) -> dict:
        return {"best": self.best, "n": self.n,
                "candidates": {k: v.to_dict() for k, v in self.candidates.items()}}


def _fit(name: str, y: np.ndarray, F: np.ndarray, support: str) -> CandidateFit:
    domain_match = name == "normal" and support == "real" or name in _POSITIVE_ONLY and support == "positive"
    if name in _POSITIVE_ONLY and np.any(y <= 0):
        return CandidateFit(name, "domain_error", f"{name} needs values > 0 (min {y.min():.6g})", domain_match)
    if name == "normal":
        x, z = y, stats.norm.ppf(F)
    elif name == "lognormal":
        x, z = np.log(y), stats.norm.ppf(F)
    elif name == "weibull":
        x, z = np.log(y), np.log(-np.log1p(-F))
    else:
        x, z = y, -np.log1p(-F)
    if x.size < 3 or np.ptp(x) == 0:
        return CandidateFit(name, "degenerate", f"needs >= 3 distinct values with positive weight (got {x.size})",
                            domain_match, qq_x=x, qq_y=z)
    r = float(np.corrcoef(x, z)[0, 1])
    if name == "exponential":
        lam = float(np.dot(x, z) / np.dot(x, x))
        params = {"lambda": lam}
        slope = lam
    else:
        fit = stats.linregress(x, z)
        slope = float(fit.slope)
        if name == "weibull":
            params = {"tau": slope, "lambda": float(np.exp(fit.intercept))}
            if slope > 0:
                params["scale"] = float(params["lambda"] ** (-1.0 / slope))
        else:
            sigma = 1.0 / slope if slope != 0 else float("inf")
            key = "mu" if name == "normal" else "mu_L"
            params = {key: float(-fit.intercept * sigma), "sigma": float(sigma)}
            if name == "lognormal":
                params["median"] = float(np.exp(params["mu_L"]))
    if not slope > 0:
        return CandidateFit(name, "bad_fit", "QQ regression slope is not positive", domain_match, r, params, x, z)
    return CandidateFit(name, "ok", "", domain_match, r, params, x, z)


def identify_distribution(values, weights=None, support: Literal["real", "positive"] = "real",
                          candidates=CANDIDATES) -> DistributionIdentification:
    """QQ-regression fits of the candidate distributions to weighted samples (6.3.1).

    NaN values are left out. A candidate that cannot be fitted gets a status (never raises),
    so one failing candidate never hides the others.
    """
    if support not in ("real", "positive"):
        raise ValueError(f"support must be 'real' or 'positive', got {support!r}")
    unknown = set(candidates) - set(CANDIDATES)
    if unknown:
        raise ValueError(f"unknown candidate distribution(s) {sorted(unknown)}; known: {CANDIDATES}")
    try:
        ecdf = weighted_ecdf(values, weights)
    except ValueError as exc:
        fits = {c: CandidateFit(c, "no_data", str(exc)) for c in candidates}
        return DistributionIdentification(fits, None, 0)
    keep = ecdf.p > 0
    y, F = ecdf.x[keep], ecdf.midpoints[keep]
    fits = {}
    for name in candidates:
        with np.errstate(divide="ignore", invalid="ignore"):
            try:
                fits[name] = _fit(name, y, F, support)
            except (ValueError, FloatingPointError, ZeroDivisionError) as exc:
                fits[name] = CandidateFit(name, "error", str(exc))
    ok = [f for f in fits.values() if f.status == "ok" and f.domain_match and np.isfinite(f.r)]
    best = max(ok, key=lambda f: f.r).name if ok else None
    return DistributionIdentification(fits, best, ecdf.n)
