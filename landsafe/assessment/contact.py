"""Probability of inadvertent ground contact per DTM pixel (thesis 8.2.3, eq. 8.4-8.7).

The belly clearance over flat ground is x_gc,flat ~ N(mu_gc, sigma_gc^2) (eq. 8.4, fitted on
the flat soil case, Table 8-6); the roughness of a pixel is R ~ N(R_hat, sigma_R^2) (eq. 8.5).
Both are independent, so the residual clearance is x_gc = x_gc,flat - R ~
N(mu_gc - R_hat, sigma_gc^2 + sigma_R^2) (eq. 8.6) and contact happens if x_gc <= 0 (eq. 8.7).
Negative roughness (a depression under the footprint, thesis 7.2) adds to the clearance.
"""

from __future__ import annotations

import numpy as np
from scipy import special

__all__ = ["residual_clearance", "contact_probability"]


def residual_clearance(roughness_m, roughness_sigma_m, mu_gc: float, sigma_gc: float):
    """Mean and standard deviation (m) of the residual clearance x_gc of eq. 8.6."""
    if not sigma_gc >= 0:
        raise ValueError(f"sigma_gc must be >= 0, got {sigma_gc!r}")
    r = np.asarray(roughness_m, dtype=float)
    sr = np.asarray(roughness_sigma_m, dtype=float)
    if np.any(sr[np.isfinite(sr)] < 0):
        raise ValueError("roughness_sigma_m must be >= 0")
    return mu_gc - r, np.sqrt(sigma_gc**2 + sr**2)


def contact_probability(roughness_m, roughness_sigma_m, mu_gc: float, sigma_gc: float):
    """P_contact = Phi(-mu / sigma) of eq. 8.7 with mu, sigma from eq. 8.6, SI (m).

    A zero total sigma gives the deterministic limit (1 if mu <= 0 else 0).
    Example of 8.2.3: R = 0.45 m, sigma_R = 0.05 m, Table 8-6 soil case -> about 0.078.
    """
    mu, sd = residual_clearance(roughness_m, roughness_sigma_m, mu_gc, sigma_gc)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = special.ndtr(-mu / sd)
    p = np.where(sd > 0, p, np.where(mu <= 0, 1.0, 0.0))
    return np.where(np.isnan(mu) | np.isnan(sd), np.nan, p)
