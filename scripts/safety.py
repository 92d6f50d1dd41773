"""Snakemake shim of rule safety: failure maps + P0/P1 -> Table 8-8 (thesis eq. 1.3, 8.4)."""

from landsafe.assessment.stage import run_safety

run_safety(snakemake)  # noqa: F821 (injected by Snakemake)
