"""Model consistency check (thesis 5.2.1, Table 5-1): the built Drake plant against the LEM-4C."""

from __future__ import annotations

from landsafe.lander.spec import LanderSpec
from landsafe.touchdown.plant import build_model

# Table 5-1: property -> (physical model, thesis numerical model), SI.
TABLE_5_1: dict[str, tuple[float | None, float]] = {
    "mass": (310.7, 310.9),
    "I_xx": (141.4, 146.1),
    "I_yy": (None, 110.5),
    "I_zz": (None, 110.5),
    "x_COM": (0.115, 0.118),
    "ground_clearance": (0.806, 0.778),
    "footprint_diameter": (2.400, 2.388),
}
UNITS = {"mass": "kg", "I_xx": "kg m2", "I_yy": "kg m2", "I_zz": "kg m2", "x_COM": "m",
         "ground_clearance": "m", "footprint_diameter": "m"}


def consistency_rows(spec: LanderSpec) -> list[dict]:
    """Table 5-1 rows: physical, thesis model, this plant, deviation of this plant from both."""
    mass, com, inertia = build_model(spec).mass_properties()
    ours = {"mass": mass, "I_xx": inertia[0, 0], "I_yy": inertia[1, 1], "I_zz": inertia[2, 2],
            "x_COM": com[0], "ground_clearance": spec.ground_clearance,
            "footprint_diameter": spec.footprint_diameter}
    rows = []
    for key, (physical, thesis) in TABLE_5_1.items():
        value = float(ours[key])
        rows.append({
            "property": key, "physical": physical if physical is not None else float("nan"),
            "thesis_model": thesis, "this_model": value,
            "deviation_from_physical": (value - physical) / physical if physical else float("nan"),
            "deviation_from_thesis_model": (value - thesis) / thesis, "unit": UNITS[key]})
    return rows
