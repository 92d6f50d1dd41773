"""Exponential trend of a failure probability over a terrain property (eq. 6.21, 8.3).

F_trend(theta) = a exp(b theta), fitted by least squares on ln P = ln a + b theta. Used where
P_fail(theta) is no distribution function (strut strokes, 6.4.3, Table 8-5). Points with P = 0
have no logarithm: they are left out and listed in ``excluded``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import stats

from landsafe.stats.probability_curve import FitError, usable_points

__all__ = ["Trend", "fit_trend"]


@dataclass(frozen=True)
class Trend:
    """A fitted trend a exp(b theta); r is the correlation of (theta, ln P)."""

    a: float
    b: float
    r: float
    theta: np.ndarray
    p: np.ndarray
    used: np.ndarray
    excluded: list = field(default_factory=list)

    def __call__(self, theta) -> np.ndarray:
        return self.a * np.exp(self.b * np.asarray(theta, float))

    @property
    def residuals(self) -> np.ndarray:
        return self(self.theta) - self.p

    def to_dict(self) -> dict:
        return {"a": self.a, "b": self.b,
                "gof": {"r": self.r, "max_abs_residual": float(np.max(np.abs(self.residuals[self.used])))},
                "points": [[float(t), float(q)] for t, q in zip(self.theta[self.used], self.p[self.used])],
                "residuals": [[float(t), float(d)] for t, d in zip(self.theta, self.residuals)],
                "excluded": list(self.excluded)}


def fit_trend(theta, p, min_points: int = 2) -> Trend:
    """Fit eq. 6.21 to failure probabilities ``p`` at terrain-property values ``theta``."""
    theta, p = np.asarray(theta, float), np.asarray(p, float)
    ok, excluded = usable_points(theta, p, need_positive_theta=False, allow_one=True)
    if ok.sum() < max(2, min_points):
        raise FitError(f"trend fit needs >= {max(2, min_points)} points with P > 0 (got {int(ok.sum())})")
    if np.ptp(theta[ok]) == 0:
        raise FitError("all usable points have the same theta")
    fit = stats.linregress(theta[ok], np.log(p[ok]))
    r = float(fit.rvalue) if np.ptp(np.log(p[ok])) > 0 else 0.0
    return Trend(float(np.exp(fit.intercept)), float(fit.slope), r, theta, p, ok, excluded)
