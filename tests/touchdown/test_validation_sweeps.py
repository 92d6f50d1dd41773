"""The sensitivity sweeps of ``landsafe.bench validation`` run the validation stage's set-up."""

from __future__ import annotations

import math

import numpy as np

from landsafe.bench.validation import GAPS, SET_DOWN_STARTS, calibration_sweep, obstacle_sweep, set_down_account
from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.validation import run_drop_test


def test_obstacle_sweep_at_the_default_gap_is_the_validation_run(lem4c):
    rows = obstacle_sweep()
    assert len(rows) == 3 * len(GAPS)
    default = [r for r in rows if r["gap"] == ValidationConfig().obstacle_gap]
    for row in default:
        ref = run_drop_test(lem4c, row["test"], settings=TouchdownConfig())
        assert row["status"] == ref.status
        for key in ("primary_stroke", "stability_distance", "max_tilt"):
            np.testing.assert_equal(row[key], ref.measures[key])
        assert row["t_ground"] < row["t_face"]  # the leading pads land before the face, then slide into it


def test_calibration_sweep_at_the_default_readings_is_the_validation_run(lem4c):
    """The joint sweep's set at the defaults reproduces drop test 2 of the validation stage; a set
    whose test 2 tips is scored against all four tests (ramp friction 0.2 tips it, docs)."""
    grid = {"contact_damping_ratio": (TouchdownConfig().contact_damping_ratio,), "pad_mass": (2.7,),
            "gap": (ValidationConfig().obstacle_gap,), "obstacle_height": (ValidationConfig().obstacle_height,),
            "mu_ramp": (0.2, ValidationConfig().mu_ramp), "rod_yield": (1.0,)}
    tipped, default = calibration_sweep(grid)
    ref = run_drop_test(lem4c, 2)
    assert default["T2"] == ref.status == "stable" and not default["admissible"]
    assert default["T2_min_d_stab"] == ref.measures["stability_distance"]
    assert tipped["T2"] == "unstable" and {"T1", "T3", "T4", "worst_miss"} <= set(tipped)
    # with the trailing pads sliding down a 0.2 ramp, test 3's secondary struts crush past 96 mm
    assert tipped["worst_miss"] > 0.2 and not tipped["admissible"]


def test_set_down_account_adds_up_to_the_pads_travel():
    """Per pad, sticking + slipping + airborne is its whole travel along the slope; its horizontal
    part (x cos 15 deg) is the platform's horizontal drift within the legs' deflection (3 mm)."""
    rows = set_down_account(t_max=0.5)
    assert [(r["v"], r["gap"]) for r in rows] == list(SET_DOWN_STARTS)
    for r in rows:
        travel = r["parts"].sum(axis=1) * math.cos(math.radians(15.0))
        assert np.all(np.abs(travel - r["drift"]) < 3e-3)
        assert np.all(np.abs(r["parts"][:, 0]) < 1e-3)   # sticking pads do not creep
