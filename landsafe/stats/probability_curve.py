"""P_fail(terrain property) as a distribution function, fitted by QQ regression (6.3.2).

The failure probabilities P_i observed at terrain-property values theta_i (slopes, deg) are
fitted like the samples of 6.3.1, but with P_i taking the place of the ECDF:

* lognormal (eq. 6.19): Phi^-1(P) = ln(theta)/sigma - mu_L/sigma      (Table 6-5; median = exp(mu_L))
* Weibull  (eq. 6.20): ln(-ln(1-P)) = tau ln(theta) + ln(lambda)      (Table 6-4)

r is the Pearson correlation of the QQ coordinates, the residuals are
Delta P = F(theta_i) - P_i (Table 6-6). Points with P in {0, 1} or theta <= 0 have no finite
QQ coordinate; they are left out of the regression, listed in ``excluded`` and still get a
residual. The nominal and the confidence-bound P_i are fitted separately (Table 6-4/6-5 rows
"nominal" and "95 %": the bound curve is a fit to the bound points, not a band).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from scipy import stats

__all__ = ["FitError", "ProbabilityCurve", "fit_probability_curve", "usable_points"]

FAMILIES = ("lognormal", "weibull")


class FitError(ValueError):
    """A P_fail(theta) model cannot be fitted (too few usable points, no increase ...)."""


def usable_points(theta, p, need_positive_theta: bool, allow_one: bool = False) -> tuple[np.ndarray, list]:
    """Mask of points with a finite QQ coordinate and the reasons for the others."""
    theta, p = np.asarray(theta, float), np.asarray(p, float)
    if theta.shape != p.shape or theta.ndim != 1:
        raise FitError(f"theta and p must be 1-D of one length (got {theta.shape} and {p.shape})")
    ok = np.ones(theta.shape, bool)
    excluded = []
    for i, (t, q) in enumerate(zip(theta, p)):
        why = None
        if not (np.isfinite(t) and np.isfinite(q)):
            why = "not finite"
        elif not 0.0 <= q <= 1.0:
            raise FitError(f"probability {q!r} at theta={t!r} is outside [0, 1]")
        elif q == 0.0:
            why = "P = 0"
        elif q == 1.0 and not allow_one:
            why = "P = 1"
        elif need_positive_theta and t <= 0:
            why = "theta <= 0"
        if why:
            ok[i] = False
            excluded.append({"theta": float(t), "p": float(q), "reason": why})
    return ok, excluded


@dataclass(frozen=True)
class ProbabilityCurve:
    """A fitted P_fail(theta) distribution function."""

    family: str
    params: dict
    r: float
    theta: np.ndarray
    p: np.ndarray
    used: np.ndarray
    excluded: list = field(default_factory=list)

    def frozen(self):
        """The fitted distribution of theta as a frozen scipy distribution."""
        if self.family == "lognormal":
            return stats.lognorm(s=self.params["sigma"], scale=np.exp(self.params["mu_L"]))
        return stats.weibull_min(c=self.params["tau"], scale=self.params["scale"])

    def __call__(self, theta) -> np.ndarray:
        return self.frozen().cdf(np.asarray(theta, float))

    @property
    def residuals(self) -> np.ndarray:
        """Table 6-6: Delta P = F(theta_i) - P_i at every point."""
        return self(self.theta) - self.p

    def to_dict(self) -> dict:
        return {"family": self.family, "params": dict(self.params), "gof": {"r": self.r,
                "max_abs_residual": float(np.max(np.abs(self.residuals[self.used])))},
                "points": [[float(t), float(q)] for t, q in zip(self.theta[self.used], self.p[self.used])],
                "residuals": [[float(t), float(d)] for t, d in zip(self.theta, self.residuals)],
                "excluded": list(self.excluded)}


def fit_probability_curve(theta, p, family: Literal["lognormal", "weibull"] = "lognormal",
                          min_points: int = 3) -> ProbabilityCurve:
    """Fit P_fail(theta) as a lognormal or Weibull CDF by QQ regression (Tables 6-4, 6-5)."""
    if family not in FAMILIES:
        raise ValueError(f"family must be one of {FAMILIES}, got {family!r}")
    theta, p = np.asarray(theta, float), np.asarray(p, float)
    ok, excluded = usable_points(theta, p, need_positive_theta=True)
    if ok.sum() < max(2, min_points):
        raise FitError(f"{family} fit needs >= {max(2, min_points)} points with 0 < P < 1 and theta > 0 "
                       f"(got {int(ok.sum())})")
    x = np.log(theta[ok])
    if np.ptp(x) == 0:
        raise FitError("all usable points have the same theta")
    z = stats.norm.ppf(p[ok]) if family == "lognormal" else np.log(-np.log1p(-p[ok]))
    fit = stats.linregress(x, z)
    if not fit.slope > 0:
        raise FitError(f"{family} fit: P_fail does not increase with theta (QQ slope {fit.slope:.3g})")
    if family == "lognormal":
        sigma = 1.0 / fit.slope
        mu_L = -fit.intercept * sigma
        params = {"mu_L": float(mu_L), "sigma": float(sigma), "median": float(np.exp(mu_L))}
    else:
        tau, lam = float(fit.slope), float(np.exp(fit.intercept))
        params = {"tau": tau, "lambda": lam, "scale": float(lam ** (-1.0 / tau))}
    return ProbabilityCurve(family, params, float(fit.rvalue), theta, p, ok, excluded)
