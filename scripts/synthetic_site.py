"""Snakemake shim of rule synthetic_site: generate the synthetic landing site -> dem.tif, quality.tif."""

from landsafe.terrain.stage import run_synthetic_site

run_synthetic_site(snakemake)  # noqa: F821 (injected by Snakemake)
