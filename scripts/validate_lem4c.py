"""Snakemake shim of rule validate_lem4c: the LEM-4C drop-test validation (thesis 5.2) -> results/validation/lem4c/."""

from landsafe.touchdown.validation.stage import run_validate_lem4c

run_validate_lem4c(snakemake)  # noqa: F821 (injected by Snakemake)
