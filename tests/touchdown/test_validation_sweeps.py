"""The sensitivity sweeps of ``landsafe.bench validation`` run the validation stage's set-up."""

from __future__ import annotations

import math

import numpy as np
import pytest

from landsafe.bench.validation import (CALIBRATION_GRID, CALIBRATIONS, OFFSETS, SET_DOWN_STARTS, _variant,
                                      calibration_rows, calibration_sets, obstacle_sweep, set_down_account)
from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.validation import run_drop_test


def test_obstacle_sweep_at_the_default_offset_is_the_validation_run(lem4c):
    rows = obstacle_sweep()
    assert len(rows) == 3 * len(OFFSETS)
    default = [r for r in rows if r["offset"] == ValidationConfig().obstacle_offset]
    for row in default:
        ref = run_drop_test(lem4c, row["test"], settings=TouchdownConfig())
        assert row["status"] == ref.status
        for key in ("primary_stroke", "stability_distance", "max_tilt"):
            np.testing.assert_equal(row[key], ref.measures[key])
    # a face 10 cm downhill of the landing point: the pads land on the ramp and only later slide into it
    far = [r for r in rows if r["offset"] == 0.1]
    assert all(r["t_face"] > r["t_ground"] + 0.02 for r in far)


def _one_set(**keys) -> dict:
    grid = {k: (v[0],) for k, v in CALIBRATION_GRID.items()}
    grid.update({k: (v,) for k, v in keys.items()})
    return grid


def test_calibration_sweep_at_the_default_readings_is_the_validation_run(lem4c):
    """The joint sweep's set at the defaults reproduces the validation stage's drop tests; every
    test is scored (full) and the set is admissible only with all four outcomes right."""
    cfg, settings = ValidationConfig(), TouchdownConfig()
    grid = _one_set(mu_ramp=cfg.mu_ramp, contact_damping_ratio=settings.contact_damping_ratio,
                    pad_mass=lem4c.leg.footpad.mass, obstacle_height=cfg.obstacle_height,
                    offset=cfg.obstacle_offset, rod_yield=1.0, x_com=None, i_xx=None, clearance=None)
    (row,) = list(calibration_rows(grid, full=True))
    ref = {n: run_drop_test(lem4c, n) for n in (1, 2, 3, 4)}
    assert row["T2"] == ref[2].status
    assert row["T2_min_d_stab"] == ref[2].measures["stability_distance"]
    for n in (1, 3, 4):
        assert row[f"T{n}"] == ref[n].status
    assert row["T3_s_p1"] == pytest.approx(1e3 * float(ref[3].timeseries.primary_stroke.sel(leg=1).max()), abs=1e-3)
    outcomes_right = (row["T1"], row["T2"], row["T3"], row["T4"]) == ("stable", "unstable", "stable", "stable")
    assert row["admissible"] <= outcomes_right


@pytest.mark.parametrize("name, size", [("kerb", 270), ("drake", 48), ("drake-pads", 8)])
def test_calibration_parts_partition_the_sweep(name, size):
    """``--part k/n``: the n parts hold every set exactly once, in the sweep's order when interleaved;
    every set names every reading of the sweep."""
    grid = CALIBRATIONS[name]
    whole = calibration_sets(grid)
    assert len(whole) == size and all(set(p) == set(CALIBRATION_GRID) for p in whole)
    parts = [calibration_sets(grid, (k, 3)) for k in (1, 2, 3)]
    assert sum(len(p) for p in parts) == len(whole)
    assert [parts[i % 3][i // 3] for i in range(len(whole))] == whole
    with pytest.raises(ValueError, match="4/3"):
        calibration_sets(grid, (4, 3))


def test_variant_names_an_unreachable_inertia(lem4c):
    with pytest.raises(ValueError, match="I_xx 100 kg m2 is out of reach with pad mass 4 kg"):
        _variant(lem4c, 4.0, 1.0, None, 100.0, None)


def test_variant_sets_the_measured_mass_properties(lem4c):
    """``_variant`` reaches the asked x_COM, I_xx and ground clearance (Table 4-1 tolerances) and
    keeps the total mass."""
    from landsafe.lander.mass_properties import mass_properties

    for x_com, i_xx, clearance in ((0.107, 141.4, 0.806), (0.119, 158.7, 0.778)):
        props = mass_properties(_variant(lem4c, 2.7, 1.0, x_com, i_xx, clearance))
        assert props.com[0] == pytest.approx(x_com, abs=1e-9)
        assert props.inertia[0, 0] == pytest.approx(i_xx, rel=1e-6)
        assert props.ground_clearance == pytest.approx(clearance, abs=1e-9)
        assert props.mass == pytest.approx(mass_properties(lem4c).mass, rel=1e-12)
    rods = _variant(lem4c, 2.7, 1.1).secondary_absorber
    assert rods.tension_c == pytest.approx(1.1 * lem4c.secondary_absorber.tension_c)


def test_set_down_account_adds_up_to_the_pads_travel():
    """Per pad, sticking + slipping + airborne is its whole travel along the slope; its horizontal
    part (x cos 15 deg) is the platform's horizontal drift within the legs' deflection (3 mm)."""
    rows = set_down_account(t_max=0.5)
    assert [(r["v"], r["gap"]) for r in rows] == list(SET_DOWN_STARTS)
    for r in rows:
        travel = r["parts"].sum(axis=1) * math.cos(math.radians(15.0))
        assert np.all(np.abs(travel - r["drift"]) < 3e-3)
        assert np.all(np.abs(r["parts"][:, 0]) < 1e-3)   # sticking pads do not creep
