"""The Snakemake backbone: dry runs of every shipped config, lint, bad config, end-to-end CI run."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from workflow_helpers import REPO, copy_workflow, run_snakemake

pytestmark = pytest.mark.workflow

SHIPPED = sorted(p.name for p in (REPO / "config").glob("*.yaml"))


@pytest.mark.parametrize("configfile", SHIPPED)
def test_dry_run_with_no_results(workflow_copy, configfile):
    proc = run_snakemake(workflow_copy, "--dry-run", "--configfile", f"config/{configfile}")
    assert "Nothing to be done" not in proc.stdout, "a dry run with no results must schedule jobs"


def test_lint_reports_nothing(workflow_copy):
    proc = run_snakemake(workflow_copy, "--lint", "--configfile", "config/ci.yaml", check=False)
    assert proc.returncode == 0, proc.stdout + proc.stderr


@pytest.mark.parametrize("edit, key", [
    ({"sampling": {"n_sampels": 3}}, "sampling.n_sampels"),
    ({"sampling": {"n_samples": -3}}, "sampling.n_samples"),
    ({"run": {"seed": "abc"}}, "run.seed"),
])
def test_invalid_config_fails_before_any_job(workflow_copy, edit, key):
    config = yaml.safe_load((workflow_copy / "config" / "ci.yaml").read_text())
    for section, values in edit.items():
        config.setdefault(section, {}).update(values)
    (workflow_copy / "config" / "bad.yaml").write_text(yaml.safe_dump(config))
    proc = run_snakemake(workflow_copy, "--cores", "1", "--configfile", "config/bad.yaml", check=False)
    assert proc.returncode != 0
    assert key in proc.stdout + proc.stderr
    assert not (workflow_copy / "results").exists() or not any((workflow_copy / "results").rglob("*.*"))


@pytest.fixture(scope="module")
def ci_run(tmp_path_factory) -> Path:
    """One real end-to-end run of config/ci.yaml (every stage, tiny sizes)."""
    workdir = copy_workflow(tmp_path_factory.mktemp("e2e") / "wf")
    run_snakemake(workdir, "--cores", "2", "--configfile", "config/ci.yaml")
    return workdir


def test_end_to_end_outputs_carry_provenance(ci_run):
    import rasterio
    import xarray as xr

    results = ci_run / "results"
    files = [p for p in results.rglob("*") if p.is_file() and p.name != "README.md"]
    assert files, "the CI run produced no results"
    assert not [p for p in files if p.name.startswith(".") and ".tmp-" in p.name], "temporary files left behind"
    for path in files:
        if path.suffix == ".nc":
            with xr.open_dataset(path) as ds:
                assert "config_hash" in ds.attrs and "landsafe_version" in ds.attrs, path
        elif path.suffix == ".tif":
            with rasterio.open(path) as src:
                assert "config_hash" in src.tags() and src.crs is not None, path
        elif path.suffix == ".json":
            assert "config_hash" in json.loads(path.read_text())["provenance"], path
        elif path.suffix == ".csv":
            assert path.read_text().startswith("# "), path


def test_end_to_end_rerun_has_nothing_to_do(ci_run):
    proc = run_snakemake(ci_run, "--dry-run", "--configfile", "config/ci.yaml")
    assert "Nothing to be done" in proc.stdout + proc.stderr
