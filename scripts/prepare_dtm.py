"""Snakemake shim: ingest a user DTM (any GDAL raster) -> dem.tif (heights in m), quality.tif."""

from landsafe.logs import setup_logging
from landsafe.terrain.pipeline import prepare_user_site

log = setup_logging(snakemake.log[0])  # noqa: F821
info = prepare_user_site(snakemake.params.site, snakemake.output.dem, snakemake.output.quality,  # noqa: F821
                         snakemake.config, snakemake.wildcards.site)  # noqa: F821
log.info("DTM of site %s ingested: %s", snakemake.wildcards.site, info)  # noqa: F821
