"""The dispersion stage on files: terrain rasters in, P0/P1 rasters, encounter table, plots out.

Stage contract (docs/architecture.md): :func:`run_dispersion` is rule ``dispersion``'s one call
(``scripts/dispersion.py``); :func:`build_dispersion` the step, with its typed section.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any

import numpy as np

from landsafe.dispersion import plots
from landsafe.dispersion.config import DispersionConfig
from landsafe.dispersion.encounter import QUANTITIES
from landsafe.dispersion.hazard_maps import cell_hazard_maps
from landsafe.dispersion.site_dispersion import MAP_NAMES, encounter_rows, site_dispersion, summary, zone_grid
from landsafe.io import write_json, write_table
from landsafe.logs import setup_logging
from landsafe.provenance import provenance as provenance_of
from landsafe.raster import as_raster, open_raster, plot_extent, write_raster
from landsafe.schema import typed
from landsafe.terrain.config import LandingZoneConfig

ENCOUNTER_UNITS = {"quantity": "1", "direction": "1", "threshold": "see threshold_unit", "threshold_unit": "1",
                   "p_without_hda": "1", "p_with_hda": "1"}
ENCOUNTER_DESCRIPTIONS = {
    "quantity": f"terrain property ({', '.join(QUANTITIES)})",
    "direction": "'>=': P(property >= threshold); '<=': P(property <= threshold)",
    "threshold": "threshold x (slope deg, roughness m, illumination 8-bit DN)",
    "threshold_unit": "unit of the threshold",
    "p_without_hda": "probability to land on such a cell without HDA (p0)",
    "p_with_hda": "probability to land on such a cell with HDA (p1)",
}


def build_dispersion(inputs: Mapping[str, str], outputs: Mapping[str, str], cfg: DispersionConfig,
                     landing_zone: LandingZoneConfig | Mapping[str, Any], site: str, provenance: Mapping[str, Any],
                     log: logging.Logger) -> dict:
    """P0 (eq. 8.8), the HDA gates and P1 (eq. 8.9), encounter curves (Fig. 8-14) and plots.

    ``inputs`` names the terrain rasters (``slope``, ``roughness``, ``illumination``,
    ``hillshade``); ``outputs`` the files of rule ``dispersion``. Returns the summary record.
    """
    rasters = {name: open_raster(inputs[name]) for name in MAP_NAMES}
    ref = rasters["slope"]
    zone = typed(landing_zone, LandingZoneConfig)
    grid = zone_grid(zone.center, zone.size, cfg.cell_size, ref.rio.transform(), ref.shape)
    log.info("site %s: landing zone %d x %d cells of %g m, west %.1f, north %.1f", site, grid.shape[0],
             grid.shape[1], grid.cell_size, grid.x_min, grid.y_max)
    maps = cell_hazard_maps({name: (r.values, r.rio.transform()) for name, r in rasters.items()}, grid)
    result = site_dispersion(cfg, grid, maps, log=log)
    for key, p, what in (("p0", result.p0, "without HDA (initial dispersion, eq. 8.8)"),
                         ("p1", result.p1, "with HDA (after the decision gates, eq. 8.9)")):
        write_raster(outputs[key], as_raster(p, crs_wkt=ref.rio.crs.to_wkt(), transform=grid.transform),
                     provenance=provenance, units="1", description=f"probability to land in the cell {what}",
                     nodata=None, dtype="float64")
    rows = encounter_rows(cfg, result, maps)
    write_table(outputs["encounter"], rows, provenance=provenance, units=ENCOUNTER_UNITS,
                descriptions=ENCOUNTER_DESCRIPTIONS)
    info = summary(cfg, result, maps)
    write_json(outputs["summary"], info, provenance)
    log.info("mass outside the zone %.3e; quoted encounters %s", info["mass_outside_zone"], info["quoted_encounters"])

    title = f"{site}: {cfg.decision_method} HDA, {len(cfg.gates)} gate(s)"
    plots.plot_cell_probabilities(outputs["cells_png"], grid, result.p0, result.p1, title)
    hill = open_raster(inputs["hillshade"])
    plots.plot_contours(outputs["contours_png"], grid, result.p0, result.p1, np.asarray(hill.values),
                        plot_extent(hill.rio.transform(), hill.shape), title)
    plots.plot_encounter(outputs["encounter_png"], rows, title)
    return info


def run_dispersion(job) -> dict:
    """Rule ``dispersion``: P0, the HDA gates, P1, encounter curves and plots of a site (8.3)."""
    log = setup_logging(job.log[0])
    site = job.wildcards.site
    prov = provenance_of(job.config, site=site, stage="dispersion")
    return build_dispersion(job.input, job.output, typed(job.params.dispersion, DispersionConfig),
                            job.params.landing_zone, site, prov, log)
