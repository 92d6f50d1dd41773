"""Snakemake shim of rule `dispersion`: P0, HDA gates, P1, encounter curves and plots (8.3)."""

from landsafe.logs import setup_logging

log = setup_logging(snakemake.log[0])  # noqa: F821 (snakemake object)

import numpy as np  # noqa: E402

from landsafe.dispersion import plots  # noqa: E402
from landsafe.dispersion.config import DispersionConfig  # noqa: E402
from landsafe.dispersion.encounter import QUANTITIES  # noqa: E402
from landsafe.dispersion.hazard_maps import cell_hazard_maps  # noqa: E402
from landsafe.dispersion.site_dispersion import MAP_NAMES, encounter_rows, site_dispersion, summary, zone_grid  # noqa: E402
from landsafe.io import write_json, write_raster, write_table  # noqa: E402
from landsafe.provenance import provenance  # noqa: E402
from landsafe.terrain.dem import read_dem  # noqa: E402

sm = snakemake  # noqa: F821
site = sm.wildcards.site
cfg = DispersionConfig.model_validate(sm.params.dispersion)
zone = sm.params.landing_zone
rasters = {name: read_dem(sm.input[name]) for name in MAP_NAMES}
ref = rasters["slope"]
grid = zone_grid(zone["center"], zone["size"], cfg.cell_size, ref.attrs["transform"], ref.shape)
log.info("site %s: landing zone %d x %d cells of %g m, west %.1f, north %.1f", site, grid.shape[0], grid.shape[1],
         grid.cell_size, grid.x_min, grid.y_max)
maps = cell_hazard_maps({name: (r.values, r.attrs["transform"]) for name, r in rasters.items()}, grid)
result = site_dispersion(cfg, grid, maps, log=log)
prov = provenance(sm.config, site=site, stage="dispersion")
for key, p, what in (("p0", result.p0, "without HDA (initial dispersion, eq. 8.8)"),
                     ("p1", result.p1, "with HDA (after the decision gates, eq. 8.9)")):
    write_raster(sm.output[key], p, crs_wkt=ref.attrs["crs_wkt"], transform=grid.transform, provenance=prov,
                 units="1", description=f"probability to land in the cell {what}", nodata=None, dtype="float64")
rows = encounter_rows(cfg, result, maps)
write_table(sm.output.encounter, rows, provenance=prov,
            units={"quantity": "1", "direction": "1", "threshold": "see threshold_unit", "threshold_unit": "1",
                   "p_without_hda": "1", "p_with_hda": "1"},
            descriptions={"quantity": f"terrain property ({', '.join(QUANTITIES)})",
                          "direction": "'>=': P(property >= threshold); '<=': P(property <= threshold)",
                          "threshold": "threshold x (slope deg, roughness m, illumination 8-bit DN)",
                          "threshold_unit": "unit of the threshold",
                          "p_without_hda": "probability to land on such a cell without HDA (p0)",
                          "p_with_hda": "probability to land on such a cell with HDA (p1)"})
info = summary(cfg, result, maps)
write_json(sm.output.summary, info, prov)
log.info("mass outside the zone %.3e; quoted encounters %s", info["mass_outside_zone"], info["quoted_encounters"])
title = f"{site}: {cfg.decision_method} HDA, {len(cfg.gates)} gate(s)"
plots.plot_cell_probabilities(sm.output.cells_png, grid, result.p0, result.p1, title)
hill = read_dem(sm.input.hillshade)
t = hill.attrs["transform"]
extent = (t.c, t.c + t.a * hill.shape[1], t.f + t.e * hill.shape[0], t.f)
plots.plot_contours(sm.output.contours_png, grid, result.p0, result.p1, np.asarray(hill.values), extent, title)
plots.plot_encounter(sm.output.encounter_png, rows, title)
