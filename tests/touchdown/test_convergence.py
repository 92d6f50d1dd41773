"""Time-step convergence (issue item 10): halving dt changes the measures by < 3 % on a smooth case.

The full study (drop tests 1, 3 and a lunar sample at dt, dt/2, dt/4) is the benchmark
``python -m landsafe.bench touchdown --convergence``; its figures are in docs/touchdown.md.
"""

from __future__ import annotations

import pytest

from landsafe.touchdown import TouchdownConditions, simulate_touchdown
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.terrain import plane_terrain


@pytest.mark.parametrize("key", ["primary_stroke", "stability_distance", "ground_clearance"])
def test_halving_dt_changes_measures_by_less_than_3_percent(lem4c, key, _pair):
    coarse, fine = _pair
    assert abs(coarse.measures[key] - fine.measures[key]) < 0.03 * abs(fine.measures[key])


@pytest.fixture(scope="module")
def _pair(lem4c):
    cond = TouchdownConditions(v_vertical=2.5, v_horizontal=0.5, azimuth=0.3, roll=0.2)
    dt = TouchdownConfig().dt
    return [simulate_touchdown(lem4c, plane_terrain(0.0), cond, "R", "L", TouchdownConfig(dt=step, t_max=1.0))
            for step in (dt, dt / 2)]
