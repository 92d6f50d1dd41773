"""Shared fixtures: a disposable copy of the workflow and the real-data folder."""

from __future__ import annotations

from pathlib import Path

import pytest

from workflow_helpers import SHARED_DATA, copy_workflow


@pytest.fixture
def workflow_copy(tmp_path: Path) -> Path:
    """A fresh copy of the workflow in a temporary folder, with no results present."""
    return copy_workflow(tmp_path / "wf")


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """``../shared/data`` (third-party DTMs; never copied into the repo); skips when absent."""
    if not SHARED_DATA.is_dir():
        pytest.skip("../shared/data is absent (a user's clone has no shared folder)")
    return SHARED_DATA


@pytest.fixture(scope="session")
def slurm_tutorial(tmp_path_factory) -> tuple[Path, str]:
    """Tutorial 4 (docs/tutorials/slurm.md) run as written on the one-node SLURM, in a fresh copy
    of the workflow: its tested blocks submit the CI case study through the shipped profile.
    Shared by tests/docs/test_tutorials.py and tests/workflow/test_cluster.py (one cluster run).
    Returns the workflow directory and the log. Skips when no SLURM node answers, unless
    LANDSAFE_REQUIRE_CLUSTER=1 (set by .ci/run, which starts the cluster)."""
    import os

    from tutorials import node_cpus, run_tutorial

    if node_cpus() is None:
        message = "no SLURM node answers (start one: workflow/profiles/slurm/local-cluster.sh start)"
        if os.environ.get("LANDSAFE_REQUIRE_CLUSTER") == "1":
            pytest.fail(message + "; LANDSAFE_REQUIRE_CLUSTER=1")
        pytest.skip(message)
    workdir = copy_workflow(tmp_path_factory.mktemp("slurm") / "wf")
    return workdir, run_tutorial("slurm.md", workdir, timeout=2400)
