"""Every campaign measure (``MEASURES``) equals its definition evaluated on the recorded time series.

The measures are running extremes folded in the compiled loop; the ``record=True`` series is
written from the same step outputs. With ``record_every = 1`` every step is a row, so each
extreme must be reproduced from the series exactly (eq. 6.12-6.16, 3.4). This ties the slot
of each measure to its physical meaning: a swapped pair (tension <-> compression, d_stab <->
d_gc ...) differs from its definition by the whole difference of the two peaks.

Cases: drop tests 1, 3, 4 (Earth, rigid; test 4 has tension >> compression, test 3 the
reverse) and one lunar touchdown of the RLL on regolith.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from landsafe.lander import load_lander_spec
from landsafe.touchdown import MEASURES, TouchdownConditions, simulate_touchdown
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.terrain import Terrain
from landsafe.touchdown.validation import run_drop_test

LANDERS = Path(__file__).resolve().parents[2] / "config" / "landers"
SETTINGS = TouchdownConfig(record_every=1)


def _first_contact(ds) -> int:
    """Row of the first step with a loaded footpad (the start of eq. 6.12, 6.13 and the peak load)."""
    loaded = (ds.pad_normal_force > 0.0).any("leg").values
    assert loaded.any(), "the run never touched the ground"
    return int(np.argmax(loaded))


def definitions(ds, settings: TouchdownConfig) -> dict[str, float]:
    """Each measure from its definition on the series (``MEASURES`` long names)."""
    k = _first_contact(ds)
    ext = ds.secondary_extension.values  # + tension
    t = ds.time.values
    hold = max(1, round(settings.rest_hold / settings.dt))
    return {
        "stability_distance": float(ds.stability_distance.values[k:].min()),   # min over planes and time
        "ground_clearance": float(ds.ground_clearance.values[k:].min()),
        "primary_stroke": max(0.0, float(ds.primary_stroke.values.max())),     # max compression, legs, time
        "secondary_tension": max(0.0, float(ext.max())),                        # max extension
        "secondary_compression": max(0.0, float(-ext.min())),                   # max shortening
        "peak_acceleration": float(ds.acceleration.values[k:].max()),
        "max_tilt": float(ds.tilt.values.max()),
        "final_tilt": float(ds.tilt.values[-1]),
        "final_drift": float(np.hypot(ds.x.values[-1] - ds.x.values[0], ds.y.values[-1] - ds.y.values[0])),
        # the run stops after ``hold`` steps at rest; the rest began at the first of them
        "time_to_rest": float(t[-1] - (hold - 1) * settings.dt - t[k]),
    }


#: How closely each definition must match. Exact (round-off) for the extremes folded from the
#: very step outputs that are recorded; the tilt is recorded at the step's start and the end
#: state after it, the drift starts at t = 0 and the series after step 1, so these two may
#: differ by one step of motion (rate * dt, speed * dt; dt = 5e-4 s, rates < 2 rad/s, speeds < 3 m/s).
TOLERANCE = {"final_tilt": 2.0 * SETTINGS.dt, "final_drift": 3.0 * SETTINGS.dt}


def _assert_measures_match(res, settings=SETTINGS):
    assert res.status != "failed", res.reason
    ds = res.timeseries
    assert ds.sizes["time"] == res.steps  # every step is a row
    expected = definitions(ds, settings)
    assert set(expected) == set(MEASURES) == set(res.measures)
    for name, value in expected.items():
        if name == "time_to_rest" and (res.status != "stable" or res.reason):
            assert math.isnan(res.measures[name]), name  # never at rest
            continue
        assert res.measures[name] == pytest.approx(value, rel=1e-12, abs=TOLERANCE.get(name, 1e-12)), name


@pytest.fixture(scope="module")
def drop_results(lem4c):
    return {n: run_drop_test(lem4c, n) for n in (1, 3, 4)}


@pytest.mark.parametrize("number", [1, 3, 4])
def test_drop_test_measures_are_their_time_series_definitions(drop_results, number):
    _assert_measures_match(drop_results[number])


def test_tension_and_compression_are_distinguishable(drop_results):
    """The cases above would catch a swap: test 4 pulls its secondary struts, test 3 crushes them."""
    t4, t3 = drop_results[4].measures, drop_results[3].measures
    assert t4["secondary_tension"] > 3.0 * t4["secondary_compression"]
    assert t3["secondary_compression"] > 1.2 * t3["secondary_tension"]
    assert t4["primary_stroke"] != pytest.approx(t4["secondary_tension"], rel=0.1)


def test_lunar_sample_measures_are_their_time_series_definitions():
    rll = load_lander_spec(LANDERS / "rll.yaml")
    cond = TouchdownConditions(v_vertical=2.2, v_horizontal=0.6, azimuth=0.4, roll=0.3, pitch=0.03, yaw=-0.02)
    res = simulate_touchdown(rll, Terrain(slope=math.radians(10.0)), cond, soil="S", gravity="L",
                             settings=SETTINGS, record=True)
    assert res.status == "stable"
    _assert_measures_match(res)
    m = res.measures
    # a lunar touchdown is not an Earth drop: d_stab and d_gc are different numbers, both positive
    assert m["stability_distance"] > 2.0 * m["ground_clearance"] > 0.0
