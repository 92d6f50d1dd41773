"""Results do not depend on the interpreter: the CI case study's campaign shards rerun under another
Python (3.12 with Drake 1.58 against 3.11 with Drake 1.51.1) equal the local run in value.

The other interpreter is LANDSAFE_OTHER_PYTHON (a venv with landsafe installed; .ci/run makes one
with Python 3.12 and sets it). Without it the test skips, unless LANDSAFE_REQUIRE_OTHER_PYTHON=1."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from workflow_helpers import REPO

pytestmark = pytest.mark.workflow

# Runs in the other interpreter: shard 0 of every campaign case of config/ci.yaml, as rule
# simulate_shard does, each written to <out>/<case>.nc.
_SHARDS = """
import json, sys
from pathlib import Path
from landsafe.campaigns.cases import config_cases
from landsafe.campaigns.shards import run_case_shard
from landsafe.campaigns.targets import case_lander_file
from landsafe.config import config_dict, load_config

cfg = config_dict(load_config("config/ci.yaml", base_dir="."))
out = Path(sys.argv[1])
for case in config_cases(cfg):
    ds = run_case_shard(case, 0, cfg["run"]["seed"], cfg["sampling"], case_lander_file(cfg, case), cfg["touchdown"])
    ds.to_netcdf(out / f"{case}.nc")
from importlib.metadata import version
print(json.dumps({"python": sys.version.split()[0], "drake": version("drake"), "numba": version("numba")}))
"""


def test_campaign_shards_equal_across_interpreters(ci_run, tmp_path):
    import xarray as xr

    other = os.environ.get("LANDSAFE_OTHER_PYTHON")
    if not other:
        if os.environ.get("LANDSAFE_REQUIRE_OTHER_PYTHON") == "1":
            pytest.fail("LANDSAFE_OTHER_PYTHON is not set but LANDSAFE_REQUIRE_OTHER_PYTHON=1")
        pytest.skip("no other interpreter (set LANDSAFE_OTHER_PYTHON to a venv's python with landsafe installed)")
    env = {**os.environ, "PYTHONPATH": str(REPO), "PYTHONHASHSEED": "0"}
    proc = subprocess.run([other, "-c", _SHARDS, str(tmp_path)], cwd=ci_run, env=env, capture_output=True,
                          text=True, timeout=1200)
    assert proc.returncode == 0, proc.stderr[-4000:]
    versions = json.loads(proc.stdout.strip().splitlines()[-1])
    assert versions["python"].rsplit(".", 1)[0] != f"{sys.version_info[0]}.{sys.version_info[1]}", \
        f"LANDSAFE_OTHER_PYTHON is this interpreter's version ({versions['python']})"
    shards = sorted(tmp_path.glob("*.nc"))
    assert shards, "the other interpreter wrote no shard"
    for path in shards:
        local = ci_run / "results" / "campaigns" / "shards" / path.stem / "0000.nc"
        with xr.open_dataset(path) as theirs, xr.open_dataset(local) as ours:
            xr.testing.assert_equal(theirs.load().drop_attrs(), ours.load().drop_attrs())
