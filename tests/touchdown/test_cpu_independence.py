"""The touchdown chain gives the same bits whatever BLAS kernel the CPU selects.

OpenBLAS chooses its kernels by CPU (with or without FMA, other summation orders), so a product
through numpy's ``@`` / ``np.dot`` / ``np.linalg.norm`` may differ in the last bit between
machines, and a touchdown amplifies one ulp of a leg's inertia into a visible change of its
strokes (landsafe/numerics.py). The lander model and the kernel therefore avoid BLAS; this test
forces OpenBLAS's plain SSE3 kernels (``OPENBLAS_CORETYPE=Prescott``, runnable on every x86-64
CPU) in a subprocess and requires the model arrays and a touchdown's final state of the default
kernels, bit for bit. The committed references (tests/data/touchdown_kernel_reference.json, the
golden CI summary) then hold on any machine.
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys

import pytest

PROBE = r"""
import json
from pathlib import Path
from landsafe.bench.touchdown import sample_conditions
from landsafe.lander import load_lander_spec
from landsafe.touchdown import simulate_touchdown
from landsafe.touchdown.plant import build_model
from landsafe.touchdown.terrain import plane_terrain
from landsafe.touchdown.validation import run_drop_test
out = {}
for name in ("lem4c", "rll"):
    spec = load_lander_spec(Path("config/landers") / f"{name}.yaml")
    m = build_model(spec)
    out[name] = {k: v.tolist() for k, v in vars(m).items() if hasattr(v, "tolist")}
    r = simulate_touchdown(spec, plane_terrain(15.0), sample_conditions(2, seed=7)[1], "R", "L")
    out[name]["final_state"] = r.final_state.tolist()
    out[name]["ground_clearance"] = r.measures["ground_clearance"]
    soil = simulate_touchdown(spec, plane_terrain(0.0), sample_conditions(2, seed=7)[0], "S", "L")
    out[name]["soil"] = [*soil.final_state.tolist(), soil.measures["final_drift"]]
out["drop test 3"] = run_drop_test(load_lander_spec(Path("config/landers/lem4c.yaml")), 3).final_state.tolist()
print(json.dumps(out))
"""


def _probe(coretype: str | None) -> dict:
    env = dict(os.environ)
    env.pop("OPENBLAS_CORETYPE", None)
    if coretype:
        env["OPENBLAS_CORETYPE"] = coretype
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH")) if p)
    proc = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, env=env, cwd=root,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"), reason="OpenBLAS core types are x86-64 names")
def test_model_and_touchdown_do_not_depend_on_the_blas_kernel():
    default, sse3 = _probe(None), _probe("Prescott")
    assert sse3["drop test 3"] == default.pop("drop test 3"), "drop test 3 differs with OpenBLAS's SSE3 kernels"
    for lander in default:
        for key, value in default[lander].items():
            assert sse3[lander][key] == value, f"{lander}: {key} differs with OpenBLAS's SSE3 kernels"
