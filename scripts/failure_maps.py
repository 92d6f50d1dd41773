"""Snakemake shim of rule failure_maps: terrain rasters + failure models -> maps (thesis 8.2)."""

from landsafe.assessment.failure_maps import MODES
from landsafe.assessment.plots import plot_failure_maps
from landsafe.assessment.run import TERRAIN_LAYERS, build_failure_maps
from landsafe.io import write_json
from landsafe.logs import setup_logging
from landsafe.provenance import provenance
from landsafe.raster import open_raster

log = setup_logging(snakemake.log[0])  # noqa: F821 (injected by Snakemake)
sm = snakemake  # noqa: F821
site = sm.wildcards.site
log.info("failure maps of %s: terrain rasters + failure models -> maps", site)
params = sm.params
prov = provenance(sm.config, stage="assessment", site=site, lander=params.lander,
                  failure_models=dict(params.failure_models))
out_maps = {mode: sm.output[mode] for mode in MODES}
out_maps["any"] = sm.output.composite
result = build_failure_maps(
    {name: sm.input[name] for name in TERRAIN_LAYERS},
    {mode: sm.input[f"model_{mode}"] for mode in MODES},
    out_maps, sm.output.classes, lander=params.lander, confidence=float(params.confidence),
    thresholds=list(params.class_thresholds), provenance=prov, landing_zone=dict(params.landing_zone))
write_json(sm.output.summary, {"site": site, "lander": params.lander, "confidence": params.confidence,
                               "class_thresholds": list(params.class_thresholds), **result["summary"]}, prov)
hillshade = open_raster(sm.input.hillshade).values
plot_failure_maps(result["maps"], result["grid"].rio.transform(), list(params.class_thresholds), sm.output.png,
                  hillshade=hillshade, window=result["window"],
                  title=f"{params.lander} at {site}, landing zone: zones of failure probability (Fig. 8-9)",
                  dpi=int(params.plot_dpi), fits=result["summary"]["fits"],
                  unassessed=list(result["summary"]["unfitted"]) + ([] if result["summary"]["composite_modes"] else ["any"]),
                  bound_only=result["summary"]["bound_only"])
log.info("failure maps of %s written", site)
