"""Probability to encounter a terrain property, with and without HDA (8.3, Fig. 8-14).

For a landing-probability map p (p0 without HDA, p1 with HDA) and a cell map v:

    P(slope >= x) = sum p[slope >= x],  P(roughness >= x) = sum p[roughness >= x],
    P(illumination <= x) = sum p[illumination <= x].

Probabilities are absolute: they do not include the mass that lands outside the zone or on
cells without data (both reported separately in summary.json), so each curve starts at the mass
on cells with data.
"""

from __future__ import annotations

import numpy as np

# quantity -> (unit, direction): ">=" hazards grow with the value, "<=" dark is the hazard
QUANTITIES = {"slope": ("deg", ">="), "roughness": ("m", ">="), "illumination": ("1", "<=")}


def exceedance(p: np.ndarray, values: np.ndarray, thresholds: np.ndarray, direction: str) -> np.ndarray:
    """sum of p over the cells with ``values >= x`` (or ``<= x``) for every threshold x."""
    p = np.asarray(p, float).ravel()
    v = np.asarray(values, float).ravel()
    ok = np.isfinite(v)
    p, v = p[ok], v[ok]
    order = np.argsort(v, kind="stable")
    v, p = v[order], p[order]
    cum = np.concatenate([[0.0], np.cumsum(p)])
    if direction == ">=":
        return cum[-1] - cum[np.searchsorted(v, thresholds, side="left")]
    if direction == "<=":
        return cum[np.searchsorted(v, thresholds, side="right")]
    raise ValueError(f"direction must be '>=' or '<=' (got {direction!r})")


def thresholds_for(values: np.ndarray, step: float) -> np.ndarray:
    """0, step, 2 step ... up to the first multiple strictly above the largest value.

    So every ">=" curve ends at probability 0 (an exact multiple of the step gets one threshold
    more) and every "<=" curve at the total mass on cells with data.
    """
    top = float(np.nanmax(values)) if np.isfinite(values).any() else 0.0
    # + 1e-9: an exact multiple whose quotient rounds to k - ulp still counts as reaching k
    return step * np.arange(int(np.ceil(top / step + 1e-9)) + 1)


def encounter_table(p0: np.ndarray, p1: np.ndarray, maps: dict[str, np.ndarray],
                    steps: dict[str, float]) -> list[dict]:
    """Rows (quantity, direction, threshold, unit, p_without_hda, p_with_hda) for every map."""
    rows = []
    for name, values in maps.items():
        unit, direction = QUANTITIES[name]
        x = thresholds_for(values, steps[name])
        without, with_hda = exceedance(p0, values, x, direction), exceedance(p1, values, x, direction)
        rows += [{"quantity": name, "direction": direction, "threshold": float(t), "threshold_unit": unit,
                  "p_without_hda": float(a), "p_with_hda": float(b)} for t, a, b in zip(x, without, with_hda)]
    return rows
