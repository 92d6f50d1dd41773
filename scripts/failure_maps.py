"""Snakemake shim of rule failure_maps: terrain rasters + failure models -> maps (thesis 8.2)."""

from landsafe.assessment.stage import run_failure_maps

run_failure_maps(snakemake)  # noqa: F821 (injected by Snakemake)
