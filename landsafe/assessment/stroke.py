"""Probability of exceeding a strut stroke limit per DTM pixel (thesis 8.2.2, eq. 8.3).

P = a * exp(b * S) with S the slope in deg (trend of eq. 6.21, parameters of Table 8-5). The
trend is evaluated at the upper slope bound S_ub (eq. 8.2) for the primary strut and the
secondary strut in compression, and at the lower bound S_lb for the secondary strut in tension
(its b < 0: tension exceedance grows on shallow ground). The trend is an empirical fit, not a
distribution; values above 1 (far outside the fitted slope range) are clipped to 1.
"""

from __future__ import annotations

import numpy as np

from landsafe.assessment.instability import slope_confidence_bounds

__all__ = ["stroke_exceedance_probability", "stroke_probability_map", "BOUND_OF_MODE"]

#: Which end of the slope confidence interval each stroke mode is evaluated at (8.2.2).
BOUND_OF_MODE = {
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


def stroke_probability_map(mode: str, slope_deg, slope_sigma_deg, n_inliers, a: float, b: float,
                           confidence: float = 0.95):
    """Per-pixel exceedance probability of a stroke mode at the bound 8.2.2 prescribes for it."""
    if mode not in BOUND_OF_MODE:
        raise ValueError(f"unknown stroke mode {mode!r}; known: {sorted(BOUND_OF_MODE)}")
    lower, upper = slope_confidence_bounds(slope_deg, slope_sigma_deg, n_inliers, confidence)
    s = upper if BOUND_OF_MODE[mode] == "upper" else lower
    return stroke_exceedance_probability(s, a, b)
