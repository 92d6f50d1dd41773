"""Snakemake shim: the LEM-4C drop-test validation (thesis 5.2) -> results/validation/lem4c/."""

from pathlib import Path

from landsafe.lander import load_lander_spec
from landsafe.logs import setup_logging
from landsafe.provenance import provenance
from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.validation import run_validation

log = setup_logging(snakemake.log[0])  # noqa: F821
cfg = ValidationConfig.model_validate(snakemake.params.validation)  # noqa: F821
settings = TouchdownConfig.model_validate(snakemake.params.touchdown)  # noqa: F821
spec = load_lander_spec(snakemake.input.lander)  # noqa: F821
run_validation(spec, cfg, settings, Path(snakemake.output.drop_tests).parent,  # noqa: F821
               provenance(snakemake.config, lander=spec.name, stage="validation"), log=log)  # noqa: F821
