"""Snakemake shim of rule case_statistics:
a campaign -> results/statistics/{case}.json + ECDF and QQ plots (thesis 6.3.1)."""

from landsafe.stats.stage import run_case_statistics

run_case_statistics(snakemake)  # noqa: F821 (injected by Snakemake)
