"""Snakemake shim of rule terrain_statistics:
statistics.csv and plots of a site's slope/roughness rasters (Figs. 7-13..7-15)."""

from landsafe.terrain.stage import run_terrain_statistics

run_terrain_statistics(snakemake)  # noqa: F821 (injected by Snakemake)
