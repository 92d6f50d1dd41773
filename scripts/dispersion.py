"""Snakemake shim of rule dispersion: P0, HDA gates, P1, encounter curves and plots (thesis 8.3)."""

from landsafe.dispersion.stage import run_dispersion

run_dispersion(snakemake)  # noqa: F821 (injected by Snakemake)
