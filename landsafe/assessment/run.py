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
    ESTIMATES,
    MODE_LABELS,
    MODES,
    SLOPE_MODES,
    TerrainLayers,
    classify,
    composite_map,
    failure_map,
    fit_description,
    joint_composite,
    load_failure_model,
    load_joint_model,
)
from landsafe.assessment.safety import SafetyResult, aggregate_to_cells, landing_safety, safety_table
from landsafe.raster import check_same_grid, open_raster, write_raster, zone_window
from landsafe.schema import typed
from landsafe.terrain.config import LandingZoneConfig

__all__ = ["MAP_NAMES", "SAFETY_COLUMNS", "TERRAIN_LAYERS", "map_paths", "read_terrain", "build_failure_maps",
           "build_safety", "safety_markdown"]

log = logging.getLogger("landsafe.assessment")

#: Terrain raster name -> TerrainLayers field.
TERRAIN_LAYERS = {"slope": "slope_deg", "slope_sigma": "slope_sigma_deg", "roughness": "roughness_m",
                  "roughness_sigma": "roughness_sigma_m", "n_inliers": "n_inliers"}


#: Keys of the maps: every mode and the composite (``any``), estimates and ``*_upper`` 95 % bounds.
MAP_NAMES = tuple(f"{m}{s}" for s in ("", "_upper") for m in (*MODES, "any"))


def map_paths(folder: str | Path) -> dict[str, Path]:
    """The map files of :data:`MAP_NAMES` in ``folder``, named as ``workflow/rules/assessment.smk`` names them."""
    folder = Path(folder)
    return {name: folder / (f"composite{name[3:]}.tif" if name.startswith("any") else f"failure_{name}.tif")
            for name in MAP_NAMES}


def _safety_columns() -> dict[str, str]:
    cols = {"mode": "failure mode (Table 8-8 row; 'any' = composite)", "label": "row label of Table 8-8"}
    for d, what in (("p0", "without HDA (P0)"), ("p1", "with HDA (P1)")):
        cols[f"p_safe_{d}"] = (f"probability of a safe landing {what}, estimate; unassessed mass not counted safe "
                               "(eq. 1.3)")
        cols[f"p_fail_{d}"] = f"sum_i P_land,i * P_fail|i over assessed mass {what}, estimate"
        cols[f"p_nodata_{d}"] = f"landing probability on cells/pixels without terrain data {what}"
        cols[f"p_outside_{d}"] = f"landing probability outside the landing zone (1 - sum P) {what}"
        cols[f"p_fail_upper_{d}"] = f"95 % upper bound of p_fail {what} (the failure maps' 95 % upper bounds)"
        cols[f"p_safe_lower_{d}"] = f"95 % lower bound of p_safe {what}"
        cols[f"p_safe_if_unassessed_safe_{d}"] = f"1 - p_fail {what}: the optimistic reading (estimate)"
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


def _composite(maps: Mapping[str, np.ndarray], joint: Mapping | None, modelled: list[str], terrain,
               confidence: float, which: str) -> np.ndarray:
    """Any failure: the joint slope-mode curve with ground contact, else the product rule (failure_maps doc)."""
    if not modelled:
        return np.full(terrain.shape, np.nan)
    if joint is not None:
        contact = maps["ground_contact"] if "ground_contact" in modelled else None
        comp = joint_composite(failure_map("any", joint, terrain, confidence, which), contact)
        # P(any) >= P(each mode): a mode's own (e.g. distribution-free zero-failure) bound may exceed
        # the joint curve's extrapolation; the larger is kept (NaN, nodata, stays NaN)
        return np.maximum.reduce([comp, *(maps[m] for m in modelled)])
    return composite_map(maps, modelled)


def build_failure_maps(terrain_paths: Mapping[str, str | Path], model_paths: Mapping[str, str | Path],
                       out_maps: Mapping[str, str | Path], out_classes: str | Path, *, lander: str,
                       confidence: float, thresholds, provenance: Mapping,
                       landing_zone: LandingZoneConfig | Mapping | None = None) -> dict:
    """Write ``failure_{mode}.tif`` and ``failure_{mode}_upper.tif`` for every mode, the composite
    (keys ``any`` and ``any_upper``) and the classes (of the composite's 95 % bound, as 8.2 maps the
    95 % curves).

    Returns the maps (estimate keys ``mode``, bound keys ``mode_upper``), the grid, the
    landing-zone window (``landing_zone`` = the site's ``{center, size}``; None = whole DTM) and a
    summary: per map the share of pixels per class (class 0 = nodata) over the DTM and over the
    landing zone, the unfitted modes (``unfitted``, unassessed), the modes without any exceedance
    (``bound_only``), what each map was fitted from (``fits``) and the composite's rule
    (``composite_rule``: the joint slope-mode curve, or the product with its independence).
    """
    terrain, ref = read_terrain(terrain_paths)
    maps: dict[str, np.ndarray] = {}
    models: dict[str, dict] = {}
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
        models[mode] = model
        summary["groups"][mode] = model.get("group")
        summary["fits"][mode] = fit_description(model)
        if model.get("bound_only") and model["kind"] != "none":
            summary["bound_only"].append(mode)
            log.warning("mode %s: no exceedance observed in group %s; its map is the per-case bound model "
                        "(estimate 0, bound the zero-failure bounds)", mode, model.get("group"))
        if model.get("fit_rejected"):
            log.warning("mode %s: %s", mode, model["fit_rejected"])
        if model["kind"] == "none":
            summary["unfitted"][mode] = model.get("reason", "")
            log.warning("mode %s has no fitted model (%s): its map is all nodata (unassessed)",
                        mode, model.get("reason", ""))
        else:
            modelled.append(mode)
    # one joint curve when the slope modes come from one group's file that has it
    slope_files = {str(model_paths[m]) for m in SLOPE_MODES}
    joint = load_joint_model(next(iter(slope_files))) if len(slope_files) == 1 else None
    if joint is not None and joint["kind"] == "none":
        joint = None
    summary["composite_rule"] = (
        "1 - (1 - P_joint)(1 - P_contact): the slope modes' union counted per touchdown (group "
        f"{joint.get('group')}), ground contact independent given the pixel (another case; roughness)"
        if joint is not None else
        "1 - prod(1 - P_mode): every mode independent given the pixel (the slope modes come from different "
        "groups or the group has no joint curve)")
    for which in ESTIMATES:
        suffix = "" if which == "estimate" else "_upper"
        part = {mode: failure_map(mode, models[mode], terrain, confidence, which) for mode in MODES}
        part["any"] = _composite(part, joint, modelled, terrain, confidence, which)
        maps.update({f"{k}{suffix}": v for k, v in part.items()})
    summary["composite_modes"] = modelled
    summary["fits"]["any"] = ((f"joint slope-mode curve ({fit_description(joint)}) with ground contact"
                               if joint is not None else f"product of {len(modelled)} modes")
                              if modelled else "unassessed: no failure model")
    for name, m in maps.items():
        cls = classify(m, thresholds)
        summary["classes"][name] = {int(k): float(np.mean(cls == k)) for k in range(len(thresholds) + 2)}
        zone_cls = cls[window]
        summary["classes_landing_zone"][name] = {int(k): float(np.mean(zone_cls == k))
                                                 for k in range(len(thresholds) + 2)}
        mode, which = (name[:-6], "upper") if name.endswith("_upper") else (name, "estimate")
        meta = dict(provenance, failure_mode=mode, estimate=which,
                    failure_model_group=str(summary["groups"].get(mode, "")), confidence=confidence, lander=lander)
        if mode == "any":
            meta["composite_modes"] = ",".join(modelled)
            meta["composite_rule"] = summary["composite_rule"]
        what = "95 % upper bound" if which == "upper" else "estimate"
        write_raster(out_maps[name], ref.copy(data=m), provenance=meta, units="1",
                     description=f"P_fail | land in pixel ({what}): {MODE_LABELS[mode]} (thesis 8.2)")
        log.info("%s: %.4f %% nodata, max %.3g", name, 100 * np.mean(np.isnan(m)),
                 np.nanmax(m) if np.isfinite(m).any() else float("nan"))
    write_raster(out_classes, ref.copy(data=classify(maps["any_upper"], thresholds)),
                 provenance=dict(provenance, class_thresholds=json.dumps(list(thresholds))), units="1",
                 description="Fig. 8-9 class of the composite's 95 % bound: 0 no data, k = 1 + thresholds exceeded",
                 nodata=None, dtype="uint8")
    return {"maps": maps, "grid": ref, "window": window, "summary": summary}


def build_safety(failure_paths: Mapping[str, str | Path], dispersion_paths: Mapping[str, str | Path],
                 ) -> tuple[list[dict], dict]:
    """Eq. 1.3 for every map (modes + ``any``, estimates and ``*_upper`` bounds) and every
    dispersion (``p0``, ``p1``).

    Returns the Table 8-8 rows (a bound map folds into its mode's row as the bound columns) and
    the cell aggregates (for the contribution plots).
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
                    bound_only: list[str] | None = None, fits: Mapping[str, str] | None = None,
                    composite_rule: str | None = None) -> str:
    """Table 8-8 as Markdown (percent): estimate and 95 % bound for every mode and the composite.

    Each P_safe cell is "estimate / 95 % lower bound", each P_fail cell "estimate / 95 % upper
    bound"; a lower bound is truncated down and an upper bound rounded up, so rounding never
    makes a bound less conservative. Modes in ``bound_only`` (no exceedance observed: estimate 0,
    bound from the zero-failure bounds) say so in their label. ``fits`` (mode -> text,
    ``failure_maps.json``'s ``fits``) fills the "failure model" column; ``composite_rule`` states
    the dependence the composite assumes.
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

    def bound(v, lower: bool) -> str:
        text = pct(v)
        if text == "n/a":
            return text
        if lower:  # a lower bound on P_safe: truncate, never round up
            return "> 99.99" if text == "> 99.99" else f"{np.floor(1e4 * v) / 1e2:.2f}"
        return "< 0.01" if text == "< 0.01" else f"{np.ceil(1e4 * v) / 1e2:.2f}"

    def pair(r: dict, key: str, lower: bool) -> str:
        return f"{pct(r[key])} / {bound(r.get(key.replace('_p', '_lower_p' if lower else '_upper_p', 1)), lower)}"

    lines = [
        f"# Probabilities of a safe landing: {lander} at site {site} (layout of thesis Table 8-8)",
        "",
        "P_safe = 1 - sum_i P_land,i * P_fail|i (eq. 1.3), without HDA (P0) and with HDA (P1). Every cell "
        "gives the estimate and its 95 % bound (P_safe: lower bound, P_fail: upper bound), for every mode and "
        "the composite. Unassessed mass (no terrain data, or outside the landing zone) is never counted as "
        "safe: P_safe + P_fail + unassessed = 100 %.",
        "",
        "| Probability of safety with regard to ... | P_safe [%] without HDA: estimate / 95 % lower bound "
        "| P_safe [%] with HDA: estimate / 95 % lower bound | P_fail [%] without HDA: estimate / 95 % upper bound "
        "| P_fail [%] with HDA: estimate / 95 % upper bound | no terrain data [%] without / with "
        "| outside zone [%] without / with | thesis Table 8-8 [%] without / with | failure model |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for r in rows:
        if r["mode"] == "any" and unfitted:
            r = {**r, "label": f"{r['label']}; excludes unfitted {', '.join(unfitted)}"}
        if r["mode"] in bound_only:
            r = {**r, "label": f"{r['label']} (bound only: no exceedance observed)"}
        lines.append(f"| {r['label']} | {pair(r, 'p_safe_p0', True)} | {pair(r, 'p_safe_p1', True)} "
                     f"| {pair(r, 'p_fail_p0', False)} | {pair(r, 'p_fail_p1', False)} "
                     f"| {pct(r['p_nodata_p0'])} / {pct(r['p_nodata_p1'])} "
                     f"| {pct(r['p_outside_p0'])} / {pct(r['p_outside_p1'])} "
                     f"| {pct(r['thesis_p_safe_p0'])} / {pct(r['thesis_p_safe_p1'])} | {(fits or {}).get(r['mode'], '')} |")
    lines += ["", "The thesis column is the Connecting Ridge site (thesis 8.4), shown for orientation only.",
              "Composite: " + (composite_rule or "1 - prod(1 - P_mode), every mode independent given the pixel") + ".",
              "Per dispersion cell, P_fail is the mean of the failure-map pixels whose centres lie in the cell; "
              "the cell's share of pixels without data carries its landing probability to 'no terrain data'."]
    if bound_only:
        lines += ["", "Bound-only modes (" + ", ".join(bound_only) + "): no touchdown of any case exceeded the limit. "
                  "Their estimate is 0 and their bound the per-case zero-failure bounds (docs/statistics.md), "
                  "interpolated in slope."]
    if unfitted:
        lines += ["", "Modes without a fitted failure model (all unassessed): "
                  + "; ".join(f"{m}: {why}" for m, why in unfitted.items())]
    return "\n".join(lines) + "\n"
