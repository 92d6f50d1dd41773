"""Consistency checks of a finished assessment (used by the tests and the end-to-end CI run).

``check_assessment_outputs(results, site)`` returns a list of problems (empty = all good):
every map on the terrain grid with the terrain CRS, probabilities in [0, 1], classes in range,
and the safety table's partition p_safe + p_fail + p_nodata + p_outside = 1 per row.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from landsafe.assessment.failure_maps import MODES
from landsafe.raster import check_same_grid, open_raster

__all__ = ["check_assessment_outputs"]


def check_assessment_outputs(results: str | Path, site: str, tol: float = 1e-9) -> list[str]:
    results = Path(results)
    base = results / "assessment" / site
    problems: list[str] = []
    ref = open_raster(results / "terrain" / site / "slope.tif")
    maps = [f"failure_{m}.tif" for m in MODES] + ["composite.tif", "composite_classes.tif"]
    for name in maps:
        path = base / name
        if not path.exists():
            problems.append(f"{path}: missing")
            continue
        raster = open_raster(path, masked=False)
        try:
            check_same_grid(ref, raster)
        except ValueError as exc:
            problems.append(f"{path}: {exc}")
        data = raster.values
        finite = data[np.isfinite(data)]
        upper = 255 if name == "composite_classes.tif" else 1.0
        if finite.size and (finite.min() < 0 or finite.max() > upper):
            problems.append(f"{path}: values outside [0, {upper}] ({finite.min()}, {finite.max()})")
    table = base / "safety.json"
    if not table.exists():
        problems.append(f"{table}: missing")
        return problems
    rows = json.loads(table.read_text())["rows"]
    if [r["mode"] for r in rows] != [*MODES, "any"]:
        problems.append(f"{table}: rows {[r['mode'] for r in rows]} are not the Table 8-8 modes + any")
    for r in rows:
        for d in ("p0", "p1"):
            parts = [r[f"{k}_{d}"] for k in ("p_safe", "p_fail", "p_nodata", "p_outside")]
            if any(p is None or not (-tol <= p <= 1 + tol) for p in parts):
                problems.append(f"{table}: {r['mode']} {d}: a probability outside [0, 1]: {parts}")
            elif not math.isclose(sum(parts), 1.0, abs_tol=1e-6):
                problems.append(f"{table}: {r['mode']} {d}: p_safe + p_fail + p_nodata + p_outside = {sum(parts)}")
    return problems
