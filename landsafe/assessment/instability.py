"""Probability of an unstable touchdown per DTM pixel (thesis 8.2.1, eq. 8.1, 8.2).

The fitted P_fail(slope) curve of the instability mode is evaluated not at the slope estimate
S of a pixel but at the upper bound of its one-sided confidence interval (eq. 8.2)::

    S_ub = S + sigma_S / sqrt(eta) * t_{q; eta - 1}

with eta the number of inliers of the robust plane fit (thesis 7.2) and t the Student-t
quantile. Reading made here: the worked example of 8.2.1 (eta = 20, "95 %" -> t = 1.72) uses
the one-sided quantile q = confidence (t_{0.95;19} = 1.729), not the two-sided 0.975 one that
the subscript alpha/2 of eq. 8.2 suggests (t_{0.975;19} = 2.09 would give S_ub = 11.86 deg
instead of the thesis's 11.76 deg). The same q gives the lower bound S_lb used for the
secondary-strut tension trend (8.2.2).
"""

from __future__ import annotations

import numpy as np
from scipy import special, stats

__all__ = [
    "slope_confidence_bounds",
    "lognormal_instability",
    "weibull_instability",
    "instability_probability",
    "weibull_instability_probability",
]


_MAX_TABLE_DOF = 100_000


def _t_quantile(n_inliers: np.ndarray, confidence: float) -> np.ndarray:
    """One-sided Student-t quantile t_{confidence; eta - 1}; NaN where eta < 2 (no dof left).

    eta is an inlier count, so the quantile is tabulated once per integer dof and looked up
    (a per-pixel ``t.ppf`` costs seconds on a 6 Mpx site); non-integer eta falls back to ppf.
    """
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must lie in (0, 1), got {confidence!r}")
    eta = np.asarray(n_inliers, dtype=float)
    dof = eta - 1.0
    valid = np.isfinite(dof) & (dof >= 1.0)
    dv = dof[valid]
    if dv.size and np.all(dv == np.round(dv)) and dv.max() <= _MAX_TABLE_DOF:
        table = stats.t.ppf(confidence, np.arange(1, int(dv.max()) + 1))
        t = np.full(eta.shape, np.nan)
        t[valid] = table[dv.astype(np.int64) - 1]
        return t
    with np.errstate(invalid="ignore"):
        return stats.t.ppf(confidence, np.where(valid, dof, np.nan))


def slope_confidence_bounds(slope_deg, slope_sigma_deg, n_inliers, confidence: float = 0.95):
    """Lower and upper confidence bounds of a pixel's slope estimate (eq. 8.2), in deg.

    ``slope_sigma_deg`` is the standard deviation of the slope estimate of the window (eq. 7.8)
    and ``n_inliers`` its eta. The half-width is sigma_S / sqrt(eta) * t_{confidence; eta-1}.
    The lower bound is clipped at 0 deg: a slope magnitude cannot be negative (documented
    reading; it matters only for the tension trend whose exponent b is negative).
    Pixels with eta < 2, or NaN inputs, give NaN (unassessed).
    """
    s = np.asarray(slope_deg, dtype=float)
    sig = np.asarray(slope_sigma_deg, dtype=float)
    eta = np.asarray(n_inliers, dtype=float)
    if np.any(sig[np.isfinite(sig)] < 0):
        raise ValueError("slope_sigma_deg must be >= 0")
    t = _t_quantile(eta, confidence)
    with np.errstate(invalid="ignore", divide="ignore"):
        half = sig / np.sqrt(eta) * t
    upper = s + half
    lower = np.maximum(s - half, 0.0)
    lower = np.where(np.isfinite(half), lower, np.nan)
    return lower, upper


def lognormal_instability(slope_deg, mu_L: float, sigma: float):
    """Lognormal P_fail(slope) = Phi((ln S - mu_L) / sigma) (eq. 8.1; Table 8-4 parameters).

    ``mu_L`` is the mean of ln(slope in deg), ``sigma`` its standard deviation. Zero for S <= 0.
    """
    if not sigma > 0:
        raise ValueError(f"lognormal sigma must be > 0, got {sigma!r}")
    s = np.asarray(slope_deg, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = special.ndtr((np.log(np.where(s > 0, s, np.nan)) - mu_L) / sigma)
    return np.where(s <= 0, 0.0, p)


def weibull_instability(slope_deg, k: float, lam: float):
    """Weibull P_fail(slope) = 1 - exp(-(S / lambda)^k), the alternative family of Table 6-5."""
    if not (k > 0 and lam > 0):
        raise ValueError(f"Weibull k and lambda must be > 0, got k={k!r}, lambda={lam!r}")
    s = np.asarray(slope_deg, dtype=float)
    return stats.weibull_min.cdf(s, k, scale=lam)


def instability_probability(slope_deg, slope_sigma_deg, n_inliers, mu_L: float, sigma: float,
                            confidence: float = 0.95):
    """P_instable per pixel: the lognormal curve of eq. 8.1 at S_ub of eq. 8.2.

    Degrees at the edge, as in the thesis (the fit of Table 8-4 is in ln(deg)).
    Example of 8.2.1: S = 11.3, sigma_S = 1.2, eta = 20, Table 8-4 -> 2.1e-5.
    """
    _, upper = slope_confidence_bounds(slope_deg, slope_sigma_deg, n_inliers, confidence)
    p = lognormal_instability(upper, mu_L, sigma)
    return np.where(np.isfinite(upper), p, np.nan)


def weibull_instability_probability(slope_deg, slope_sigma_deg, n_inliers, k: float, lam: float,
                                    confidence: float = 0.95):
    """P_instable per pixel for a Weibull P_fail(slope) fit, evaluated at S_ub (eq. 8.2)."""
    _, upper = slope_confidence_bounds(slope_deg, slope_sigma_deg, n_inliers, confidence)
    p = weibull_instability(upper, k, lam)
    return np.where(np.isfinite(upper), p, np.nan)
