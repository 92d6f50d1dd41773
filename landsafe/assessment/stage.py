"""The assessment stage (thesis 8.2, 8.4): rules ``failure_maps`` and ``safety``.

Stage contract (docs/architecture.md): one ``run_<rule>(job)`` per rule, the one call of its
``scripts/`` shim; the file-level steps are :mod:`landsafe.assessment.run`'s. Both take the typed
section ``assessment`` (:class:`AssessmentConfig`), ``failure_maps`` also the site's landing zone
(:class:`~landsafe.terrain.config.LandingZoneConfig`).
"""

from __future__ import annotations

import json
from pathlib import Path

from landsafe.assessment.config import AssessmentConfig
from landsafe.assessment.failure_maps import MODES
from landsafe.assessment.plots import plot_contributions, plot_failure_maps
from landsafe.assessment.run import SAFETY_COLUMNS, TERRAIN_LAYERS, build_failure_maps, build_safety, safety_markdown
from landsafe.io import atomic_output, write_json, write_table
from landsafe.logs import setup_logging
from landsafe.provenance import provenance
from landsafe.raster import open_raster
from landsafe.schema import typed
from landsafe.terrain.config import LandingZoneConfig

__all__ = ["run_failure_maps", "run_safety"]


def run_failure_maps(job) -> None:
    """Rule ``failure_maps``: terrain rasters + failure models -> maps, classes and Fig. 8-9."""
    log = setup_logging(job.log[0])
    site = job.wildcards.site
    cfg = typed(job.params.assessment, AssessmentConfig)
    zone = typed(job.params.landing_zone, LandingZoneConfig)
    log.info("failure maps of %s: terrain rasters + failure models -> maps", site)
    prov = provenance(job.config, stage="assessment", site=site, lander=cfg.lander,
                      failure_models=cfg.failure_models.model_dump())
    out_maps = {mode: job.output[mode] for mode in MODES}
    out_maps.update({f"{mode}_upper": job.output[f"{mode}_upper"] for mode in MODES})
    out_maps["any"], out_maps["any_upper"] = job.output.composite, job.output.composite_upper
    thresholds = list(cfg.class_thresholds)
    result = build_failure_maps(
        {name: job.input[name] for name in TERRAIN_LAYERS}, {mode: job.input[f"model_{mode}"] for mode in MODES},
        out_maps, job.output.classes, lander=cfg.lander, confidence=cfg.confidence,
        thresholds=thresholds, provenance=prov, landing_zone=zone)
    summary = result["summary"]
    write_json(job.output.summary, {"site": site, "lander": cfg.lander, "confidence": cfg.confidence,
                                    "class_thresholds": thresholds, **summary}, prov)
    # the figure shows the 95 % bound maps, as Fig. 8-9 maps the 95 % curves (8.2)
    bounds = {name: result["maps"][f"{name}_upper"] for name in (*MODES, "any")}
    plot_failure_maps(bounds, result["grid"].rio.transform(), thresholds, job.output.png,
                      hillshade=open_raster(job.input.hillshade).values, window=result["window"],
                      title=f"{cfg.lander} at {site}, landing zone: zones of failure probability, 95 % bounds (Fig. 8-9)",
                      dpi=cfg.plot_dpi, fits=summary["fits"],
                      unassessed=list(summary["unfitted"]) + ([] if summary["composite_modes"] else ["any"]),
                      bound_only=summary["bound_only"])
    log.info("failure maps of %s written", site)


def run_safety(job) -> None:
    """Rule ``safety``: failure maps + P0/P1 -> the Table 8-8 safety table (eq. 1.3) and its plot."""
    log = setup_logging(job.log[0])
    site, cfg = job.wildcards.site, typed(job.params.assessment, AssessmentConfig)
    lander = cfg.lander
    log.info("safety of %s: failure maps + P0/P1 -> Table 8-8", site)
    summary = json.loads(Path(job.input.summary).read_text())
    prov = provenance(job.config, stage="assessment", site=site, lander=lander,
                      aggregation="mean of pixel P_fail with centres in the cell; "
                                  "nodata and outside-zone mass unassessed")
    maps = {mode: job.input[mode] for mode in MODES}
    maps.update({f"{mode}_upper": job.input[f"{mode}_upper"] for mode in MODES})
    maps["any"], maps["any_upper"] = job.input.composite, job.input.composite_upper
    rows, agg = build_safety(maps, {"p0": job.input.p0, "p1": job.input.p1})
    write_table(job.output.csv, rows, units={c: "1" for c in SAFETY_COLUMNS}, provenance=prov,
                descriptions=SAFETY_COLUMNS)
    with atomic_output(job.output.md) as tmp:
        tmp.write_text(safety_markdown(rows, site, lander, summary.get("unfitted"), summary.get("bound_only"),
                                       summary.get("fits"), summary.get("composite_rule"))
                       + f"\nProvenance: config_hash {prov['config_hash']}, landsafe {prov['landsafe_version']}.\n")
    disp = agg["dispersion"]
    plot_contributions(agg["cells"]["any"].p_fail, agg["cells"]["any"].assessed,
                       {k: r.values for k, r in disp.items()}, disp["p0"].rio.transform(), job.output.png,
                       title=f"{lander} at {site}: terms of eq. 1.3", dpi=cfg.plot_dpi)
    log.info("safety of %s written", site)
