"""The local end-to-end run of config/ci.yaml, shared by the workflow, cluster and interpreter tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from workflow_helpers import copy_workflow, run_snakemake


@pytest.fixture(scope="session")
def ci_run(tmp_path_factory) -> Path:
    """One real end-to-end run of config/ci.yaml (every stage, tiny sizes) with ``--cores 2``."""
    workdir = copy_workflow(tmp_path_factory.mktemp("e2e") / "wf")
    run_snakemake(workdir, "--cores", "2", "--configfile", "config/ci.yaml")
    return workdir
