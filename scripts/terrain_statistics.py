"""Snakemake shim: statistics.csv and plots of a site's slope/roughness rasters (Figs. 7-13..7-15)."""

from landsafe.logs import setup_logging
from landsafe.terrain.pipeline import site_statistics

log = setup_logging(snakemake.log[0])  # noqa: F821
site_statistics(dict(snakemake.input.items()), snakemake.output.table, snakemake.output.maps,  # noqa: F821
                snakemake.output.distributions, snakemake.params.site, snakemake.params.terrain,  # noqa: F821
                snakemake.config, snakemake.wildcards.site, log=log)  # noqa: F821
