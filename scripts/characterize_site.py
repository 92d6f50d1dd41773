"""Snakemake shim: slope, roughness and sigmas of a site (thesis 7.2) -> five GeoTIFFs."""

from landsafe.logs import setup_logging
from landsafe.terrain.pipeline import characterize_site

log = setup_logging(snakemake.log[0])  # noqa: F821
characterize_site(snakemake.input.dem, dict(snakemake.output.items()), snakemake.params.terrain,  # noqa: F821
                  snakemake.input.lander, snakemake.config, snakemake.wildcards.site,  # noqa: F821
                  threads=snakemake.threads, log=log)  # noqa: F821
