"""Snakemake shim: Meshcat animations of the LEM-4C drop tests -> results/validation/lem4c/test{n}.html."""

from landsafe.lander import load_lander_spec
from landsafe.logs import setup_logging
from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.replay import animate_drop_test

log = setup_logging(snakemake.log[0])  # noqa: F821
cfg = ValidationConfig.model_validate(snakemake.params.validation)  # noqa: F821
settings = TouchdownConfig.model_validate(snakemake.params.touchdown)  # noqa: F821
spec = load_lander_spec(snakemake.input.lander)  # noqa: F821
for number, path in zip(cfg.tests, snakemake.output.animations):  # noqa: F821
    animate_drop_test(spec, number, cfg, settings, path)
    log.info("drop test %d: wrote %s", number, path)
