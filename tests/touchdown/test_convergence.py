"""Time-step convergence (issue item 10): halving the default dt changes the measures by < 3 %.

Cases: a smooth lunar landing and the validation drop tests 1 and 3 (the obstacle blocks the
leading pads). The full study (dt, dt/2, dt/4, plus an ensemble of Table 6-1 samples) is the
benchmark ``python -m landsafe.bench touchdown --convergence --ensemble 30``; its figures are
in docs/touchdown.md.
"""

from __future__ import annotations

import pytest

from landsafe.touchdown import TouchdownConditions, simulate_touchdown
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.terrain import plane_terrain
from landsafe.touchdown.validation import run_drop_test

KEYS = ("primary_stroke", "stability_distance", "ground_clearance")


@pytest.mark.parametrize("case", ["smooth lunar landing", "drop test 1", "drop test 3"])
def test_halving_dt_changes_measures_by_less_than_3_percent(lem4c, case):
    dt = TouchdownConfig().dt
    coarse, fine = (_run(lem4c, case, TouchdownConfig(dt=step, t_max=1.0)) for step in (dt, dt / 2))
    for key in KEYS:
        assert abs(coarse.measures[key] - fine.measures[key]) < 0.03 * abs(fine.measures[key]), key


def _run(spec, case, settings):
    if case.startswith("drop test"):
        return run_drop_test(spec, int(case[-1]), settings=settings)
    cond = TouchdownConditions(v_vertical=2.5, v_horizontal=0.5, azimuth=0.3, roll=0.2)
    return simulate_touchdown(spec, plane_terrain(0.0), cond, "R", "L", settings)
