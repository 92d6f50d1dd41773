"""Snakemake shim of rule failure_models:
per-case statistics of a group -> results/failure_models/{group}.json + plot (6.3.2, 8.2)."""

from landsafe.stats.stage import run_failure_models

run_failure_models(snakemake)  # noqa: F821 (injected by Snakemake)
