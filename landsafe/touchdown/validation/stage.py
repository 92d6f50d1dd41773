"""The validation stage: ``results/validation/lem4c/`` (thesis 5.2; rule ``validate_lem4c``).

Writes per drop test ``test{n}.nc`` (time series) and ``test{n}.png`` (Figs. 5-4/5-5 manner),
``drop_tests.csv`` (ours vs the values reported in 5.2.2-5.2.5), ``consistency.csv`` (Table 5-1)
and, when ``validation.measured_dir`` holds ``test{n}.csv`` files of measured channels,
``scores.csv`` with eq. 5.1 / 5.2 per channel.

Stage contract (docs/architecture.md): one ``run_<rule>(job)`` per rule (``validate_lem4c``,
``animate_drop_tests``), the one call of its ``scripts/`` shim, with the typed sections
``validation`` and ``touchdown`` from the job's params; :func:`run_validation` is the step.
"""

from __future__ import annotations

from pathlib import Path

from landsafe.io import write_netcdf, write_table
from landsafe.logs import setup_logging
from landsafe.provenance import provenance
from landsafe.schema import typed
from landsafe.lander.spec import LanderSpec
from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.validation.consistency import consistency_rows
from landsafe.touchdown.validation.drop_tests import drop_test_rows, run_drop_test
from landsafe.touchdown.validation.plots import plot_drop_test
from landsafe.touchdown.validation.scoring import score_against_csv

DROP_UNITS = {"test": "1", "quantity": "1", "thesis": "see unit", "ours": "see unit", "unit": "1",
              "source": "1", "note": "1"}
CONSISTENCY_UNITS = {"property": "1", "physical": "see unit", "thesis_model": "see unit", "this_model": "see unit",
                     "deviation_from_physical": "1", "deviation_from_thesis_model": "1", "unit": "1"}
SCORE_UNITS = {"test": "1", "channel": "1", "rho": "1", "e_wa": "see unit", "unit": "1", "n": "1"}


def run_validation(spec: LanderSpec, cfg: ValidationConfig, settings: TouchdownConfig, outdir: str | Path,
                   provenance: dict, log=None) -> list[dict]:
    """Simulate the configured drop tests and write every file of the stage; returns the CSV rows."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    rows, scores = [], []
    for number in cfg.tests:
        result = run_drop_test(spec, number, cfg, settings)
        if log:
            log.info("drop test %d: %s %s %s", number, result.status, result.reason,
                     {k: round(v, 4) for k, v in result.measures.items()})
        rows += drop_test_rows(number, result)
        if result.timeseries is None:
            raise RuntimeError(f"drop test {number} produced no time series: {result.status} {result.reason}")
        ds = result.timeseries.assign_attrs(drop_test=number, status=result.status, reason=result.reason)
        write_netcdf(ds, outdir / f"test{number}.nc", provenance,
                     title=f"{spec.name} drop test {number}: simulated touchdown time series (thesis 4.3, 5.2)",
                     source=f"landsafe touchdown simulation ({settings.engine} engine) of drop test {number} of "
                            f"thesis Table 4-2")
        plot_drop_test(ds, number, outdir / f"test{number}.png")
        measured = Path(cfg.measured_dir) / f"test{number}.csv" if cfg.measured_dir else None
        if measured is not None and measured.is_file():
            scores += [{"test": number, **row} for row in score_against_csv(result.timeseries, measured)]
    write_table(outdir / "drop_tests.csv", rows, units=DROP_UNITS, provenance=provenance,
                descriptions={"thesis": "value reported in thesis 5.2.2-5.2.5 (unit column)",
                              "ours": "this model (unit column)"})
    write_table(outdir / "consistency.csv", consistency_rows(spec), units=CONSISTENCY_UNITS, provenance=provenance,
                descriptions={"deviation_from_physical": "relative", "deviation_from_thesis_model": "relative"})
    if scores:
        write_table(outdir / "scores.csv", scores, units=SCORE_UNITS, provenance=provenance,
                    descriptions={"rho": "eq. 5.1", "e_wa": "eq. 5.2, in the channel's unit"})
    return rows


def run_validate_lem4c(job) -> list[dict]:
    """Rule ``validate_lem4c``: the LEM-4C drop-test validation (5.2) -> results/validation/lem4c/."""
    from landsafe.lander import load_lander_spec

    log = setup_logging(job.log[0])
    spec = load_lander_spec(job.input.lander)
    cfg, settings = typed(job.params.validation, ValidationConfig), typed(job.params.touchdown, TouchdownConfig)
    return run_validation(spec, cfg, settings, Path(job.output.drop_tests).parent,
                          provenance(job.config, lander=spec.name, stage="validation"), log=log)


def run_animate_drop_tests(job) -> None:
    """Rule ``animate_drop_tests``: Meshcat animations of the drop tests -> results/validation/lem4c/test{n}.html."""
    from landsafe.lander import load_lander_spec
    from landsafe.touchdown.replay import animate_drop_test

    log = setup_logging(job.log[0])
    cfg, settings = typed(job.params.validation, ValidationConfig), typed(job.params.touchdown, TouchdownConfig)
    spec = load_lander_spec(job.input.lander)
    for number, path in zip(cfg.tests, job.output.animations):
        animate_drop_test(spec, number, cfg, settings, path)
        log.info("drop test %d: wrote %s", number, path)
