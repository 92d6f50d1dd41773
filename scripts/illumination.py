"""Snakemake shim: illumination (shadow + incidence, 8 bit) and hillshade of a site (8.1, 9.3)."""

from landsafe.logs import setup_logging
from landsafe.terrain.pipeline import site_illumination

log = setup_logging(snakemake.log[0])  # noqa: F821
site_illumination(snakemake.input.dem, snakemake.output.illumination, snakemake.output.hillshade,  # noqa: F821
                  snakemake.params.site, snakemake.config, snakemake.wildcards.site, log=log)  # noqa: F821
