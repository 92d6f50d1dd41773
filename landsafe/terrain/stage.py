"""The terrain stage (thesis ch. 7, 8.1, 9.3): the steps of ``workflow/rules/terrain.smk``.

The stage contract (docs/architecture.md): one ``run_<rule>(job)`` per rule, the one call of its
``scripts/`` shim, which takes the typed config sections from the job's params and calls the
step. Each step (``prepare_synthetic_site`` ...) takes its typed sections (``SiteConfig``,
``TerrainConfig``; a plain dict is validated once, ``landsafe.schema.typed``), reads its inputs
through the raster layer, calls the package and writes its outputs with provenance. Output
layout: ``results/terrain/{site}/`` (README, "Results").
"""

from __future__ import annotations

import logging

import numpy as np

from landsafe.io import write_table
from landsafe.logs import setup_logging
from landsafe.raster import check_same_grid, open_raster, write_raster, zone_window
from landsafe.provenance import provenance
from landsafe.schema import typed
from landsafe.terrain.config import SiteConfig, TerrainConfig

__all__ = ["prepare_synthetic_site", "prepare_user_site", "footprint_of", "characterize_site", "site_statistics",
           "site_illumination", "run_synthetic_site", "run_prepare_dtm", "run_characterize_site",
           "run_terrain_statistics", "run_illumination"]

_LOG = logging.getLogger("landsafe.terrain")


def prepare_synthetic_site(site: SiteConfig, dem_out, quality_out, config: dict, name: str) -> dict:
    """Generate the synthetic site of ``site['synthetic']`` into ``dem.tif`` and ``quality.tif``."""
    from landsafe.terrain.dem import QUALITY_MEANINGS
    from landsafe.terrain.synthetic import generate_site

    cfg = typed(site, SiteConfig)
    da = generate_site(cfg.synthetic)
    counts = {k: da.attrs[k] for k in ("n_craters", "n_fresh_craters", "n_boulders", "nodata_fraction")}
    prov = provenance(config, site=name, stage="terrain", **counts)
    write_raster(dem_out, da, provenance=prov, description="synthetic terrain height relative to the 1737.4 km sphere")
    write_raster(quality_out, da.quality.drop_vars("quality"), provenance={**prov, "meanings": QUALITY_MEANINGS},
                 units="1", nodata=None, dtype="uint8", description=f"DTM quality code (Fig. 8-4): {QUALITY_MEANINGS}")
    return {"shape": da.shape, **counts}


def prepare_user_site(site: SiteConfig, dem_out, quality_out, config: dict, name: str) -> dict:
    """Ingest the user DTM of ``site['dtm']`` into ``dem.tif``; its quality raster (or all 'matched')."""
    from landsafe.terrain.dem import QUALITY_MATCHED, QUALITY_MEANINGS, QUALITY_NODATA, ingest_dem

    cfg = typed(site, SiteConfig)
    prov = provenance(config, site=name, stage="terrain", dtm=cfg.dtm)
    info = ingest_dem(cfg.dtm, dem_out, provenance=prov, quality=cfg.quality, quality_out=quality_out)
    if cfg.quality is None:  # no ancillary confidence: every valid node counts as image matched
        z = open_raster(dem_out)
        q = z.copy(data=np.where(np.isfinite(z.values), QUALITY_MATCHED, QUALITY_NODATA).astype("uint8"))
        write_raster(quality_out, q, provenance=prov, units="1", nodata=None, dtype="uint8",
                     description=f"DTM quality code (Fig. 8-4): {QUALITY_MEANINGS}")
    return info


def footprint_of(terrain: TerrainConfig, lander_file) -> float:
    """d_FP (m): ``terrain.footprint`` or the pad-circle diameter of the configured lander."""
    cfg = typed(terrain, TerrainConfig)
    if cfg.footprint is not None:
        return cfg.footprint
    from landsafe.lander import load_lander_spec

    return float(load_lander_spec(lander_file).footprint_diameter)


def characterize_site(dem_path, out_paths: dict, terrain: TerrainConfig, lander_file, config: dict, name: str,
                      threads: int = 1, log: logging.Logger = _LOG) -> dict:
    """The five rasters of 7.2 for a site's ``dem.tif``, block by block."""
    import time

    from landsafe.logs import Progress
    from landsafe.terrain.characterize import OUTPUTS, characterize_file
    from landsafe.terrain.dem import DemSource

    cfg = typed(terrain, TerrainConfig)
    d_fp = footprint_of(cfg, lander_file)
    with DemSource(dem_path) as src:
        rows, cols = src.height, src.width
    prov = provenance(config, site=name, stage="terrain", lander=cfg.lander, footprint_m=d_fp,
                      outlier_rejection=int(cfg.outlier_rejection), outlier_threshold=cfg.outlier_threshold)
    start = time.perf_counter()
    info = characterize_file(dem_path, {k: out_paths[k] for k in OUTPUTS}, d_fp, provenance=prov,
                             block_rows=cfg.block_rows, reject_outliers=cfg.outlier_rejection,
                             outlier_threshold=cfg.outlier_threshold, threads=threads,
                             progress=Progress(rows, log, "DTM rows"))
    elapsed = time.perf_counter() - start
    log.info("site %s: d_FP = %.3f m, r_DTM = %.3f m -> n = %d; %d x %d px in %.1f s (%.2f Mpx/s)", name, d_fp,
             info["pixel_size"], info["window_size"], rows, cols, elapsed, rows * cols / elapsed / 1e6)
    return info


def site_statistics(inputs: dict, table_out, maps_out, distributions_out, site: SiteConfig, terrain: TerrainConfig,
                    config: dict, name: str, log: logging.Logger = _LOG) -> list[dict]:
    """statistics.csv (site and landing zone) and the plots of Figs. 7-13..7-15 / 8-3."""
    from landsafe.terrain.characterize import OUTPUTS
    from landsafe.terrain.statistics import (STATISTICS_DESCRIPTIONS, STATISTICS_UNITS, plot_distributions,
                                             plot_maps, raster_statistics)

    scfg, tcfg = typed(site, SiteConfig), typed(terrain, TerrainConfig)
    rasters = {key: open_raster(inputs[key]) for key in OUTPUTS}
    arrays = {key: (rasters[key].values, units) for key, (units, _) in OUTPUTS.items()}
    transform = rasters["slope"].rio.transform()
    lz = zone_window(transform, rasters["slope"].shape, scfg.landing_zone.center, scfg.landing_zone.size)
    regions = {"site": (slice(None), slice(None)), "landing_zone": lz}
    rows = raster_statistics(arrays, regions, tcfg.quantile)
    write_table(table_out, rows, units=STATISTICS_UNITS, descriptions=STATISTICS_DESCRIPTIONS,
                provenance=provenance(config, site=name, stage="terrain"))
    for row in rows:
        if row["quantity"] in ("slope", "roughness"):
            log.info("%s %s: p05 %.3g, median %.3g, p%02d %.3g %s", row["region"], row["quantity"], row["p05"],
                     row["p50"], round(100 * tcfg.quantile), row["at_quantile"], row["units"])
    plot_maps(maps_out, arrays, transform, lz, f"site {name}: slope and roughness (eq. 7.7, 7.10) and sigmas")
    plot_distributions(distributions_out, arrays, regions, tcfg.quantile,
                       f"site {name}: magnitude-frequency distributions (cf. Fig. 7-15)")
    return rows


def site_illumination(dem_path, illumination_out, hillshade_out, site: SiteConfig, config: dict, name: str,
                      log: logging.Logger = _LOG) -> None:
    """illumination.tif (a user image on the DTM grid, or computed: shadow + incidence) and hillshade.tif."""
    from landsafe.terrain.dem import read_dem
    from landsafe.terrain.illumination import ILLUMINATION_SHADOW, hillshade, illumination_map

    cfg = typed(site, SiteConfig)
    dem = read_dem(dem_path)
    p = dem.attrs["pixel_size"]
    prov = provenance(config, site=name, stage="terrain", sun_azimuth_deg=cfg.sun_azimuth,
                      sun_elevation_deg=cfg.sun_elevation)
    if cfg.illumination is not None:
        img = open_raster(cfg.illumination, raw=True)
        check_same_grid(dem, img)
        if img.dtype != np.uint8:
            raise ValueError(f"illumination image {cfg.illumination}: expected 8-bit (uint8), got {img.dtype}")
        image = img.values
        desc = f"illumination image supplied by the user ({cfg.illumination})"
        log.info("site %s: illumination from %s", name, cfg.illumination)
    else:
        image = illumination_map(dem.values, p, cfg.sun_azimuth, cfg.sun_elevation)
        desc = (f"illumination at sun azimuth {cfg.sun_azimuth} deg, elevation {cfg.sun_elevation} deg: "
                f"0 shadow or no DTM height, 1-255 lit (1 + 254 cos i)")
        log.info("site %s: %.1f %% of the nodes without light", name, 100 * float((image == ILLUMINATION_SHADOW).mean()))
    write_raster(illumination_out, dem.copy(data=image), provenance=prov, units="1", description=desc, nodata=None,
                 dtype="uint8")
    write_raster(hillshade_out, dem.copy(data=hillshade(dem.values, p)), provenance=prov, units="1",
                 description="hillshade (sun azimuth 315 deg, elevation 45 deg), 0 = nodata", nodata=0, dtype="uint8")


def run_synthetic_site(job) -> None:
    """Rule ``synthetic_site``: the embedded synthetic site -> dem.tif, quality.tif."""
    log = setup_logging(job.log[0])
    info = prepare_synthetic_site(job.params.site, job.output.dem, job.output.quality, job.config, job.wildcards.site)
    log.info("synthetic site %s: %s", job.wildcards.site, info)


def run_prepare_dtm(job) -> None:
    """Rule ``prepare_dtm``: a user DTM (any GDAL raster) -> dem.tif (heights in m), quality.tif."""
    log = setup_logging(job.log[0])
    info = prepare_user_site(job.params.site, job.output.dem, job.output.quality, job.config, job.wildcards.site)
    log.info("DTM of site %s ingested: %s", job.wildcards.site, info)


def run_characterize_site(job) -> None:
    """Rule ``characterize_site``: slope, roughness and sigmas of a site (7.2) -> five GeoTIFFs."""
    log = setup_logging(job.log[0])
    characterize_site(job.input.dem, dict(job.output.items()), job.params.terrain, job.input.lander, job.config,
                      job.wildcards.site, threads=job.threads, log=log)


def run_terrain_statistics(job) -> None:
    """Rule ``terrain_statistics``: statistics.csv and the plots of Figs. 7-13..7-15."""
    log = setup_logging(job.log[0])
    site_statistics(dict(job.input.items()), job.output.table, job.output.maps, job.output.distributions,
                    job.params.site, job.params.terrain, job.config, job.wildcards.site, log=log)


def run_illumination(job) -> None:
    """Rule ``illumination``: illumination (shadow + incidence, 8 bit) and hillshade (8.1, 9.3)."""
    log = setup_logging(job.log[0])
    site_illumination(job.input.dem, job.output.illumination, job.output.hillshade, job.params.site, job.config,
                      job.wildcards.site, log=log)
