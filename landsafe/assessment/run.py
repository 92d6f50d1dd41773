"""File-level steps of the assessment stage: what the two Snakemake rules call.

``build_failure_maps``: terrain rasters + failure-model JSONs -> per-mode maps, composite and
classes on the DTM grid (8.2). ``build_safety``: those maps + the P0/P1 dispersions -> the
Table 8-8 safety table (eq. 1.3). Rasters are read and written through the raster layer
(``landsafe.raster``): labelled DataArrays with their CRS and transform.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Mapping

import numpy as np

from landsafe.assessment.failure_maps import (
    MODE_LABELS,
    MODES,
    TerrainLayers,
    classify,
    composite_map,
    failure_map,
    fit_description,
    load_failure_model,
)
from landsafe.assessment.safety import SafetyResult, aggregate_to_cells, landing_safety, safety_table
from landsafe.raster import check_same_grid, open_raster, write_raster, zone_window
from landsafe.schema import typed
from landsafe.terrain.config import LandingZoneConfig

__all__ = ["SAFETY_COLUMNS", "TERRAIN_LAYERS", "read_terrain", "build_failure_maps", "build_safety", "safety_markdown"]

log = logging.getLogger("landsafe.assessment")

#: Terrain raster name -> TerrainLayers field.
TERRAIN_LAYERS = {"slope": "slope_deg", "slope_sigma": "slope_sigma_deg", "roughness": "roughness_m",
                  "roughness_sigma": "roughness_sigma_m", "n_inliers": "n_inliers"}


def _safety_columns() -> dict[str, str]:
    cols = {"mode": "failure mode (Table 8-8 row; 'any' = composite)", "label": "row label of Table 8-8"}
    for d, what in (("p0", "without HDA (P0)"), ("p1", "with HDA (P1)")):
        cols[f"p_safe_{d}"] = f"probability of a safe landing {what}, unassessed mass not counted safe (eq. 1.3)"
        cols[f"p_fail_{d}"] = f"sum_i P_land,i * P_fail|i over assessed mass {what}"
        cols[f"p_nodata_{d}"] = f"landing probability on cells/pixels without terrain data {what}"
        cols[f"p_outside_{d}"] = f"landing probability outside the landing zone (1 - sum P) {what}"
        cols[f"p_safe_if_unassessed_safe_{d}"] = f"1 - p_fail {what}: the optimistic reading"
    cols["thesis_p_safe_p0"] = "thesis Table 8-8 without HDA (Connecting Ridge; orientation only)"
    cols["thesis_p_safe_p1"] = "thesis Table 8-8 with HDA (Connecting Ridge; orientation only)"
    return cols


#: Columns of safety.csv with their descriptions (all probabilities, unit "1").
SAFETY_COLUMNS = _safety_columns()


def read_terrain(paths: Mapping[str, str | Path]):
    """The five terrain rasters of a site (keys of :data:`TERRAIN_LAYERS`) and the reference grid
    (the slope raster, a DataArray with its CRS and transform)."""
    missing = [k for k in TERRAIN_LAYERS if k not in paths]
    if missing:
        raise ValueError(f"terrain rasters missing: {missing}")
    rasters = {k: open_raster(paths[k]) for k in TERRAIN_LAYERS}
    ref = rasters["slope"]
    for r in rasters.values():
        check_same_grid(ref, r)
    layers = TerrainLayers(**{TERRAIN_LAYERS[k]: r.values for k, r in rasters.items()})
    return layers, ref


def build_failure_maps(terrain_paths: Mapping[str, str | Path], model_paths: Mapping[str, str | Path],
                       out_maps: Mapping[str, str | Path], out_classes: str | Path, *, lander: str,
                       confidence: float, thresholds, provenance: Mapping,
                       landing_zone: LandingZoneConfig | Mapping | None = None) -> dict:
    """Write ``failure_{mode}.tif`` for every mode, ``composite.tif`` (key ``any``) and the classes.

    Returns the maps, the grid, the landing-zone window (``landing_zone`` = the site's
    ``{center, size}``; None = whole DTM) and a summary: per map the share of pixels per class
    (class 0 = nodata) over the DTM and over the landing zone, the unfitted modes (``unfitted``,
    unassessed), the modes whose model is fitted to zero-failure bounds only (``bound_only``; in
    the composite, as upper bounds) and what each map was fitted from (``fits``).
    """
    terrain, ref = read_terrain(terrain_paths)
    maps: dict[str, np.ndarray] = {}
    modelled: list[str] = []
    summary: dict = {"unfitted": {}, "bound_only": [], "fits": {}, "groups": {}, "classes": {},
                     "classes_landing_zone": {}}
    zone = typed(landing_zone, LandingZoneConfig) if landing_zone is not None else None
    window = (zone_window(ref.rio.transform(), terrain.shape, zone.center, zone.size)
              if zone is not None else (slice(None), slice(None)))
    for mode in MODES:
        model = load_failure_model(model_paths[mode], mode)
        if model.get("lander") not in (None, lander):
            raise ValueError(f"failure model {model_paths[mode]} is for lander {model['lander']!r}, "
                             f"the assessment is for {lander!r} (assessment.lander)")
        summary["groups"][mode] = model.get("group")
        summary["fits"][mode] = fit_description(model)
        if model.get("bound_only") and model["kind"] != "none":
            summary["bound_only"].append(mode)
            log.warning("mode %s: no exceedance observed in group %s; its map is the conservative model fitted "
                        "to the zero-failure bounds (P_safe from it is a lower bound)", mode, model.get("group"))
        if model["kind"] == "none":
            summary["unfitted"][mode] = model.get("reason", "")
            log.warning("mode %s has no fitted model (%s): its map is all nodata (unassessed)",
                        mode, model.get("reason", ""))
        else:
            modelled.append(mode)
        maps[mode] = failure_map(mode, model, terrain, confidence)
    maps["any"] = composite_map(maps, modelled) if modelled else np.full(terrain.shape, np.nan)
    summary["composite_modes"] = modelled
    summary["fits"]["any"] = (f"composite of {len(modelled)} modes" + (", upper bound (includes bound-only modes)"
                              if summary["bound_only"] else "")) if modelled else "unassessed: no failure model"
    for name, m in maps.items():
        cls = classify(m, thresholds)
        summary["classes"][name] = {int(k): float(np.mean(cls == k)) for k in range(len(thresholds) + 2)}
        zone_cls = cls[window]
        summary["classes_landing_zone"][name] = {int(k): float(np.mean(zone_cls == k))
                                                 for k in range(len(thresholds) + 2)}
        meta = dict(provenance, failure_mode=name, failure_model_group=str(summary["groups"].get(name, "")),
                    confidence=confidence, lander=lander)
        if name == "any":
            meta["composite_modes"] = ",".join(modelled)
            meta["composite_rule"] = "1 - prod(1 - P_mode), modes independent"
        write_raster(out_maps[name], ref.copy(data=m), provenance=meta, units="1",
                     description=f"P_fail | land in pixel: {MODE_LABELS[name]} (thesis 8.2)")
        log.info("%s: %.4f %% nodata, max %.3g", name, 100 * np.mean(np.isnan(m)),
                 np.nanmax(m) if np.isfinite(m).any() else float("nan"))
    write_raster(out_classes, ref.copy(data=classify(maps["any"], thresholds)),
                 provenance=dict(provenance, class_thresholds=json.dumps(list(thresholds))), units="1",
                 description="Fig. 8-9 class of the composite: 0 no data, k = 1 + thresholds exceeded",
                 nodata=None, dtype="uint8")
    return {"maps": maps, "grid": ref, "window": window, "summary": summary}


def build_safety(failure_paths: Mapping[str, str | Path], dispersion_paths: Mapping[str, str | Path],
                 ) -> tuple[list[dict], dict]:
    """Eq. 1.3 for every map (modes + ``any``) and every dispersion (``p0``, ``p1``).

    Returns the Table 8-8 rows and the cell aggregates (for the contribution plots).
    """
    # A probability raster has no nodata (0 outside the zone); read raw values so that a
    # declared nodata value can never turn a probability into NaN.
    disp = {k: open_raster(p, masked=False) for k, p in dispersion_paths.items()}
    ref = next(iter(disp.values()))
    for d in disp.values():
        check_same_grid(ref, d)
    results: dict[str, dict[str, SafetyResult]] = {}
    cells = {}
    for name, path in failure_paths.items():
        fm = open_raster(path, masked=False)  # this stage's own maps: NaN is their nodata, and may be all
        if fm.rio.crs != ref.rio.crs:
            raise ValueError(f"failure map {path} and dispersion {ref.attrs['source']} have different CRSs")
        cells[name] = aggregate_to_cells(fm.values, fm.rio.transform(), ref.rio.transform(), ref.shape)
        results[name] = {}
        for k, d in disp.items():
            try:
                results[name][k] = landing_safety(d.values, cells[name])
            except ValueError as exc:
                raise ValueError(f"dispersion {d.attrs['source']} with failure map {path}: {exc}") from None
        for k, res in results[name].items():
            log.info("%s %s: P_safe %.6f, P_fail %.3g, nodata %.3g, outside %.3g",
                     name, k, res.p_safe, res.p_fail, res.p_nodata, res.p_outside)
    return safety_table(results, MODE_LABELS), {"cells": cells, "dispersion": disp}


def safety_markdown(rows: list[dict], site: str, lander: str, unfitted: Mapping[str, str] | None = None,
                    bound_only: list[str] | None = None, fits: Mapping[str, str] | None = None) -> str:
    """Table 8-8 as Markdown (percent), with the unassessed mass and the thesis's values beside it.

    Modes in ``bound_only`` (no exceedance observed, model fitted to zero-failure bounds) and the
    composite that includes them read as lower bounds on P_safe (">= x") and upper bounds on P_fail.
    ``fits`` (mode -> text, ``failure_maps.json``'s ``fits``) fills the "failure model" column.
    """
    bound_only = list(bound_only or [])

    def pct(v: float) -> str:
        if v is None or not np.isfinite(v):
            return "n/a"
        if 0.0 < v < 1.0 and f"{100 * v:.2f}" == "100.00":  # never round a failure risk away
            return "> 99.99"
        if 0.0 < v < 1e-4:
            return "< 0.01"
        return f"{100 * v:.2f}"

    def bounded(row: dict, key: str) -> str:
        text = pct(row[key])
        if not (row["mode"] in bound_only or (row["mode"] == "any" and bound_only)) or text == "n/a":
            return text
        if key.startswith("p_safe"):  # a lower bound on P_safe: truncate, never round up
            v = row[key]
            return ">= 99.99" if text == "> 99.99" else f">= {np.floor(1e4 * v) / 1e2:.2f}"
        return "<= 0.01" if text == "< 0.01" else f"<= {np.ceil(1e4 * row[key]) / 1e2:.2f}"

    lines = [
        f"# Probabilities of a safe landing: {lander} at site {site} (layout of thesis Table 8-8)",
        "",
        "P_safe = 1 - sum_i P_land,i * P_fail|i (eq. 1.3), without HDA (P0) and with HDA (P1). "
        "Unassessed mass (no terrain data, or outside the landing zone) is never counted as safe: "
        "P_safe + P_fail + unassessed = 100 %.",
        "",
        "| Probability of safety with regard to ... | P_safe [%] without HDA | P_safe [%] with HDA "
        "| P_fail [%] without / with | no terrain data [%] without / with | outside zone [%] without / with "
        "| thesis Table 8-8 [%] without / with | failure model |",
        "|---|---:|---:|---:|---:|---:|---:|---|",
    ]
    for r in rows:
        if r["mode"] == "any" and unfitted:
            r = {**r, "label": f"{r['label']}; excludes unfitted {', '.join(unfitted)}"}
        if r["mode"] in bound_only:
            r = {**r, "label": f"{r['label']} (bound only: no exceedance observed)"}
        lines.append(f"| {r['label']} | {bounded(r, 'p_safe_p0')} | {bounded(r, 'p_safe_p1')} "
                     f"| {bounded(r, 'p_fail_p0')} / {bounded(r, 'p_fail_p1')} "
                     f"| {pct(r['p_nodata_p0'])} / {pct(r['p_nodata_p1'])} "
                     f"| {pct(r['p_outside_p0'])} / {pct(r['p_outside_p1'])} "
                     f"| {pct(r['thesis_p_safe_p0'])} / {pct(r['thesis_p_safe_p1'])} | {(fits or {}).get(r['mode'], '')} |")
    lines += ["", "The thesis column is the Connecting Ridge site (thesis 8.4), shown for orientation only.",
              "The composite row assumes the failure modes independent given the touchdown pixel.",
              "Per dispersion cell, P_fail is the mean of the failure-map pixels whose centres lie in the cell; "
              "the cell's share of pixels without data carries its landing probability to 'no terrain data'."]
    if bound_only:
        lines += ["", "Bound-only modes (" + ", ".join(bound_only) + "): no sample of any case exceeded the limit. "
                  "Their failure model is a trend fitted to the exact binomial (Clopper-Pearson) upper bounds "
                  "(at zero failures 1 - (1 - c)^(1/N)), so their P_fail is an upper bound and P_safe a lower bound "
                  "('>='); the composite includes them and reads the same way."]
    if unfitted:
        lines += ["", "Modes without a fitted failure model (all unassessed): "
                  + "; ".join(f"{m}: {why}" for m, why in unfitted.items())]
    return "\n".join(lines) + "\n"
