"""The compiled step reproduces committed reference runs bit for bit.

A refactor of the kernel (``kernel._step`` and its parts, the workspace, the contact solve) must
keep every result identical; the end-to-end golden test (tests/workflow/test_golden.py) checks the
campaign outputs to 10 significant digits, this one checks the final state x = [q; v] of a few
touchdowns exactly (``np.array_equal``) and their measures to 1e-12 relative. Nothing in the
chain goes through BLAS, so the numbers are those of any CPU (test_cpu_independence.py). The runs
cover the drop tests with the obstacle face and the oiled plate, rigid and soil contact, a slope,
the engine thrust of eq. 3.9 and a three-legged lander. The step split of issue 14 kept every
bit; the reference was made again when BLAS left the lander model (landsafe/numerics.py). A
change of results that is meant regenerates it:

    python tests/touchdown/test_kernel_reference.py --regenerate
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from landsafe.bench.touchdown import sample_conditions
from landsafe.lander import load_lander_spec
from landsafe.lander.spec import Engine
from landsafe.touchdown import simulate_touchdown
from landsafe.touchdown.terrain import plane_terrain
from landsafe.touchdown.validation import run_drop_test

REFERENCE = Path(__file__).resolve().parents[1] / "data" / "touchdown_kernel_reference.json"
LANDERS = Path(__file__).resolve().parents[2] / "config" / "landers"
RUNS = ("drop test 1", "drop test 4", "lunar sample, 15 deg rigid", "lunar sample, flat regolith",
        "RLL with engine, 8 deg", "LEM-3C, 10 deg regolith")


def simulate(name: str):
    lem4c = load_lander_spec(LANDERS / "lem4c.yaml")
    if name.startswith("drop test"):
        return run_drop_test(lem4c, int(name[-1]))
    cond = sample_conditions(2, seed=7)[1]
    if name == "lunar sample, 15 deg rigid":
        return simulate_touchdown(lem4c, plane_terrain(15.0), cond, "R", "L")
    if name == "lunar sample, flat regolith":
        return simulate_touchdown(lem4c, plane_terrain(0.0), cond, "S", "L")
    if name == "RLL with engine, 8 deg":
        rll = load_lander_spec(LANDERS / "rll.yaml")
        rll = rll.model_copy(update={"engine": Engine(enabled=True, meco_delay=0.05, decay_time=0.1)})
        return simulate_touchdown(rll, plane_terrain(8.0), cond, "R", "L")
    return simulate_touchdown(load_lander_spec(LANDERS / "lem3c.yaml"), plane_terrain(10.0), cond, "S", "L")


def summary(result) -> dict:
    return {"status": result.status, "steps": result.steps, "final_state": [float(x) for x in result.final_state],
            "measures": result.measures}


@pytest.mark.parametrize("name", RUNS)
def test_step_reproduces_the_reference_run(name):
    ref = json.loads(REFERENCE.read_text())[name]
    ours = summary(simulate(name))
    assert (ours["status"], ours["steps"]) == (ref["status"], ref["steps"])
    assert np.array_equal(np.array(ours["final_state"]), np.array(ref["final_state"])), "final state differs"
    for key, value in ref["measures"].items():
        assert ours["measures"][key] == pytest.approx(value, rel=1e-12, nan_ok=True), key


if __name__ == "__main__" and sys.argv[1:] == ["--regenerate"]:
    data = {name: summary(simulate(name)) for name in RUNS}
    assert all(math.isfinite(x) for run in data.values() for x in run["final_state"])
    REFERENCE.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {REFERENCE}")
