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
