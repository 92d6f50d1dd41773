"""Snakemake shim of rule illumination: illumination (shadow + incidence, 8 bit) and hillshade of a site (8.1, 9.3)."""

from landsafe.terrain.stage import run_illumination

run_illumination(snakemake)  # noqa: F821 (injected by Snakemake)
