"""HDA score of a landing site, eq. 8.10, and its error half-width (Annex A5 eq. 11).

    score = 1 - (w_s s + w_r r + w_l (255 - I)) / (w_s s_max + w_r r_max + w_l (255 - I_max))   (8.10)

with w_s = 0.25, w_r = 0.5, w_l = 0.25, slope ``s`` in deg, roughness magnitude ``r`` in m and
illumination ``I`` in 8-bit DN (0 = dark). A hazard-free, fully lit cell scores 1; HIGHER = SAFER
(SPEC-INDEX reading: the sentence after 8.10 has it backwards, A5 eq. (9) takes the argmax).

Both normalisations are written as ``score = 1 - sum_k w_k h_k / d_k`` with the hazards
``h = (s, r, 255 - I)`` and one divisor ``d_k`` per term (:func:`score_divisors`):

* ``joint`` - eq. 8.10 as printed: every ``d_k = D = w_s max s + w_r max r + w_l max(255 - I)``
  over the landing zone (reading of "I_max": the value that maximises the term, i.e. the
  darkest cell, so the score spans [0, 1]). The three terms keep their units (deg, m, DN), so
  the DN term dominates: 1 DN weighs as much as 1 deg, and the roughness term is negligible.
* ``per_term`` - each hazard divided by its own largest value on the zone before weighting,
  ``d_k = max(h_k) * sum(w)``: the weights then weigh dimensionless terms, as they do when all
  three maps are 8-bit images (the form the ``255 - I`` term suggests). A map that varies less
  than its sensor error carries no ranking information, so ``max(h_k)`` is floored at the
  error bound.

Error half-width (first-order propagation of the sensor error bounds through the score, combined
in quadrature; A5 eq. 11 is the two-term, unit-weight, joint form):

    eps = sqrt(sum_k (w_k dh_k / d_k)^2)
"""

from __future__ import annotations

import math

import numpy as np

from landsafe.numerics import left_sum

FULL_ILLUMINATION = 255.0  # 8-bit grey scale of the navigation camera (8.3)
NORMALISATIONS = ("joint", "per_term")


def hazards(slope_deg, roughness_m, illumination_dn) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The three hazard terms of eq. 8.10: slope, roughness magnitude, darkness 255 - I."""
    return (np.asarray(slope_deg, float), np.abs(np.asarray(roughness_m, float)),
            FULL_ILLUMINATION - np.asarray(illumination_dn, float))


def score_divisors(slope_deg, roughness_m, illumination_dn, weights: tuple[float, float, float],
                   errors: tuple[float, float, float], normalisation: str = "joint") -> tuple[float, float, float]:
    """The divisors d_k of the module docstring from the zone's maps (NaN cells ignored)."""
    if normalisation not in NORMALISATIONS:
        raise ValueError(f"score normalisation {normalisation!r} unknown; choose one of {NORMALISATIONS}")
    maxima = []
    for h in hazards(slope_deg, roughness_m, illumination_dn):
        finite = h[np.isfinite(h)]
        if finite.size == 0:
            raise ValueError("score: a hazard map holds no valid cell on the landing zone")
        maxima.append(max(float(finite.max()), 0.0))
    if normalisation == "joint":
        d = left_sum(w * m for w, m in zip(weights, maxima))
        if d <= 0.0:
            raise ValueError("score normaliser of eq. 8.10 is 0: the zone is hazard-free under the given weights")
        return (d, d, d)
    total = left_sum(weights)
    return tuple(max(m, e) * total if max(m, e) > 0 else math.inf for m, e in zip(maxima, errors))


def score(slope_deg, roughness_m, illumination_dn, weights: tuple[float, float, float],
          divisors: tuple[float, float, float]) -> np.ndarray:
    """Eq. 8.10 per cell; NaN where any input is NaN (no data = not a landing alternative)."""
    return 1.0 - sum(w * h / d for w, h, d in zip(weights, hazards(slope_deg, roughness_m, illumination_dn), divisors))


def score_error(weights: tuple[float, float, float], errors: tuple[float, float, float],
                divisors: tuple[float, float, float]) -> float:
    """Half-width eps of the uniform score error (first-order propagation; A5 eq. 11).

    ``errors`` = (slope deg, roughness m, illumination DN) error bounds (Table 8-7 items 6, 7, 9).
    """
    return math.sqrt(left_sum((w * e / d) ** 2 for w, e, d in zip(weights, errors, divisors)))
