"""Snakemake shim: generate the synthetic landing site -> dem.tif, quality.tif."""

from landsafe.logs import setup_logging
from landsafe.terrain.pipeline import prepare_synthetic_site

log = setup_logging(snakemake.log[0])  # noqa: F821
info = prepare_synthetic_site(snakemake.params.site, snakemake.output.dem, snakemake.output.quality,  # noqa: F821
                              snakemake.config, snakemake.wildcards.site)  # noqa: F821
log.info("synthetic site %s: %s", snakemake.wildcards.site, info)  # noqa: F821
