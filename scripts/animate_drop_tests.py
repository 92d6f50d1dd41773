"""Snakemake shim of rule animate_drop_tests:
Meshcat animations of the LEM-4C drop tests -> results/validation/lem4c/test{n}.html."""

from landsafe.touchdown.validation.stage import run_animate_drop_tests

run_animate_drop_tests(snakemake)  # noqa: F821 (injected by Snakemake)
