"""python -m landsafe.touchdown.replay: a campaign sample of the CI run, rerun from its netCDF record."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from browser_helpers import scene_bytes
from workflow_helpers import REPO

pytestmark = pytest.mark.workflow

CASE = "RLL-S20-C40-R-L"


def _replay(workdir, *args):
    env = {**os.environ, "PYTHONPATH": str(REPO), "MPLBACKEND": "Agg"}
    return subprocess.run([sys.executable, "-m", "landsafe.touchdown.replay", *args], cwd=workdir, env=env,
                          capture_output=True, text=True, timeout=600)


def test_replay_writes_animation_and_plot_of_the_stored_sample(ci_run, tmp_path):
    html = tmp_path / "sample1.html"
    proc = _replay(ci_run, f"results/campaigns/{CASE}.nc", "--sample", "1", "--html", str(html))
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "sample 1: " in proc.stdout
    assert html.stat().st_size > 100_000 and html.with_suffix(".png").stat().st_size > 10_000
    assert b"/drake/lander/lower_1" in scene_bytes(html.read_text())


def test_replay_refuses_a_record_it_does_not_reproduce(ci_run, tmp_path):
    """A stored measure changed by 1 mm: the rerun no longer matches, and the command says so."""
    import xarray as xr

    with xr.open_dataset(ci_run / "results" / "campaigns" / f"{CASE}.nc") as ds:
        tampered = ds.load()
    tampered["primary_stroke"][1] = tampered["primary_stroke"][1] + 1e-3
    path = tmp_path / f"{CASE}.nc"
    tampered.to_netcdf(path)
    proc = _replay(ci_run, str(path), "--sample", "1", "--html", str(tmp_path / "x.html"))
    assert proc.returncode == 1
    assert "primary_stroke" in proc.stderr and not (tmp_path / "x.html").exists()
    proc = _replay(ci_run, str(path), "--sample", "99", "--html", str(tmp_path / "x.html"))
    assert proc.returncode == 1 and "no sample 99" in proc.stderr
