"""Probability of exceeding a strut stroke limit per DTM pixel (thesis 8.2.2, eq. 8.3).

P = a * exp(b * S) with S the slope in deg (trend of eq. 6.21, parameters of Table 8-5). The
thesis evaluates the trend at the upper slope bound S_ub (eq. 8.2) for the primary strut and the
secondary strut in compression, and at the lower bound S_lb for the secondary strut in tension:
with its Table 8-5 signs (b > 0 for compression, b < 0 for tension) that is the end of the slope
confidence interval where the trend is largest, i.e. the conservative bound. Reading (docs/
assessment.md): the end is chosen by the fitted trend's sign, not by the mode, so a trend whose
sign differs from the thesis's (our RLL's tension grows with slope) still gets the conservative
end; for the thesis's own trends the two rules agree. The trend is an empirical fit, not a
distribution; values above 1 (far outside the fitted slope range) are clipped to 1.
"""

from __future__ import annotations

import numpy as np

from landsafe.assessment.instability import slope_confidence_bounds

__all__ = ["stroke_exceedance_probability", "stroke_probability_map", "conservative_slope_bound", "trend_probability_map",
           "STROKE_MODES",
           "THESIS_BOUND_OF_MODE"]

#: The stroke limits of 8.2.2 (eq. 8.3).
STROKE_MODES = ("primary_stroke", "secondary_compression", "secondary_tension")

#: The end of the slope confidence interval the thesis names for each stroke mode (8.2.2), the
#: conservative one for its Table 8-5 signs; :func:`conservative_slope_bound` is what is used.
THESIS_BOUND_OF_MODE = {
    "primary_stroke": "upper",
    "secondary_compression": "upper",
    "secondary_tension": "lower",
}


def stroke_exceedance_probability(slope_deg, a: float, b: float):
    """Eq. 8.3: P = a * exp(b * S), S in deg, clipped to [0, 1]; NaN stays NaN.

    Example of 8.2.2: S_ub = 11.76 deg with the secondary-compression trend of Table 8-5
    (a = 1.5e-3, b = 0.1618) -> 0.010.
    """
    if not a >= 0:
        raise ValueError(f"trend coefficient a must be >= 0 (a probability scale), got {a!r}")
    s = np.asarray(slope_deg, dtype=float)
    with np.errstate(over="ignore"):
        p = a * np.exp(b * s)
    return np.where(np.isnan(s), np.nan, np.minimum(p, 1.0))


def conservative_slope_bound(b: float) -> str:
    """The end of the slope confidence interval (eq. 8.2) where a * exp(b S) is largest: "upper" for
    b >= 0, "lower" for b < 0 (module docstring)."""
    return "upper" if b >= 0 else "lower"


def trend_probability_map(slope_deg, slope_sigma_deg, n_inliers, a: float, b: float, confidence: float = 0.95):
    """Per-pixel a * exp(b S) (eq. 8.3) at the conservative end of the slope confidence interval
    (eq. 8.2) for the trend (module docstring)."""
    lower, upper = slope_confidence_bounds(slope_deg, slope_sigma_deg, n_inliers, confidence)
    s = upper if conservative_slope_bound(b) == "upper" else lower
    return stroke_exceedance_probability(s, a, b)


def stroke_probability_map(mode: str, slope_deg, slope_sigma_deg, n_inliers, a: float, b: float,
                           confidence: float = 0.95):
    """Per-pixel exceedance probability of a stroke mode (8.2.2): :func:`trend_probability_map`."""
    if mode not in STROKE_MODES:
        raise ValueError(f"unknown stroke mode {mode!r}; known: {sorted(STROKE_MODES)}")
    return trend_probability_map(slope_deg, slope_sigma_deg, n_inliers, a, b, confidence)
