"""Encounter curves (Fig. 8-14) and the dispersion config section (Table 8-7 defaults)."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from landsafe.dispersion.config import DispersionConfig
from landsafe.dispersion.encounter import encounter_table, exceedance, thresholds_for


def test_exceedance_by_hand():
    p = np.array([0.1, 0.2, 0.3, 0.4])
    slope = np.array([1.0, 5.0, np.nan, 7.5])
    np.testing.assert_allclose(exceedance(p, slope, np.array([0.0, 5.0, 5.1, 8.0]), ">="), [0.7, 0.6, 0.4, 0.0])
    ill = np.array([0.0, 5.0, 200.0, 255.0])
    np.testing.assert_allclose(exceedance(p, ill, np.array([0.0, 5.0, 254.0, 255.0]), "<="), [0.1, 0.3, 0.6, 1.0])
    with pytest.raises(ValueError, match="direction"):
        exceedance(p, ill, np.array([1.0]), ">")


def test_encounter_table_monotone():
    rng = np.random.default_rng(0)
    maps = {"slope": rng.uniform(0, 20, 100), "roughness": rng.uniform(0, 1, 100), "illumination": rng.uniform(0, 255, 100)}
    p0 = rng.dirichlet(np.ones(100))
    p1 = rng.dirichlet(np.ones(100))
    rows = encounter_table(p0, p1, maps, {"slope": 0.5, "roughness": 0.05, "illumination": 1.0})
    for name, sign in (("slope", -1), ("roughness", -1), ("illumination", 1)):
        col = np.array([r["p_without_hda"] for r in rows if r["quantity"] == name])
        assert np.all(sign * np.diff(col) >= -1e-15)
    assert thresholds_for(np.array([0.0, 2.3]), 0.5)[-1] == 2.5


@pytest.mark.parametrize("top, step, last", [(2.3, 0.5, 2.5), (2.0, 0.5, 2.5), (0.7, 0.1, 0.8), (0.0, 1.0, 1.0),
                                             (np.nan, 0.05, 0.05)])
def test_thresholds_run_to_the_first_multiple_strictly_above_the_largest_value(top, step, last):
    x = thresholds_for(np.array([np.nan, 0.0, top]), step)
    np.testing.assert_allclose(x, step * np.arange(len(x)), rtol=0, atol=1e-12)
    assert x[-1] == pytest.approx(last, abs=1e-12)


def test_thresholds_without_any_value_are_zero_and_one_step():
    np.testing.assert_array_equal(thresholds_for(np.array([np.nan, np.nan]), 0.5), [0.0, 0.5])


def test_every_encounter_curve_ends_at_its_limit():
    """'>=' curves reach 0 at their last threshold, '<=' curves the mass on cells with data,
    also when the largest value is an exact multiple of the step (here 10 deg, 0.5 m, 200 DN)."""
    p = np.array([0.2, 0.3, 0.4, 0.1])  # last cell: no data
    maps = {"slope": np.array([0.0, 3.0, 10.0, np.nan]), "roughness": np.array([0.1, 0.5, 0.2, np.nan]),
            "illumination": np.array([0.0, 200.0, 40.0, np.nan])}
    rows = encounter_table(p, p[::-1], maps, {"slope": 0.5, "roughness": 0.05, "illumination": 1.0})
    last = {r["quantity"]: r for r in rows}  # the last row of each quantity
    assert (last["slope"]["threshold"], last["slope"]["p_without_hda"]) == (pytest.approx(10.5), 0.0)
    assert (last["roughness"]["threshold"], last["roughness"]["p_without_hda"]) == (pytest.approx(0.55), 0.0)
    assert last["illumination"]["threshold"] == pytest.approx(201.0)
    assert last["illumination"]["p_without_hda"] == pytest.approx(0.9)
    assert last["illumination"]["p_with_hda"] == pytest.approx(0.1 + 0.4 + 0.3)  # p reversed: 0.2 on the no-data cell


def test_defaults_are_table_8_7():
    cfg = DispersionConfig()
    assert (cfg.ground_track_azimuth, cfg.along_track_3sigma, cfg.cross_track_3sigma) == (180.0, 360.0, 240.0)
    assert (cfg.slope_error, cfg.roughness_error, cfg.illumination_error) == (2.5, 0.35, 5.0)
    gate = cfg.gates[0]
    assert (gate.altitude, gate.lidar_fov, gate.camera_fov, gate.divert_range) == (1000.0, 20.0, 60.0, 170.0)
    assert cfg.score_weights.as_tuple() == (0.25, 0.5, 0.25)
    schema = DispersionConfig.model_json_schema()
    assert schema["properties"]["along_track_3sigma"]["unit"] == "m"


def test_bad_config_names_the_key():
    with pytest.raises(ValidationError, match="decision_method"):
        DispersionConfig(decision_method="optimal")
    with pytest.raises(ValidationError, match="score_weights"):
        DispersionConfig(score_weights={"slope": 0, "roughness": 0, "illumination": 0})
    with pytest.raises(ValidationError, match="divert_range"):
        DispersionConfig(gates=[{"divert_range": -1.0}])


def test_site_dispersion_without_and_with_gates():
    from landsafe.dispersion.initial_dispersion import CellGrid
    from landsafe.dispersion.site_dispersion import site_dispersion, summary

    grid = CellGrid.centred((0.0, 0.0), (300.0, 300.0), 10.0)
    rng = np.random.default_rng(3)
    maps = {"slope": rng.uniform(0, 15, grid.shape), "roughness": rng.uniform(-0.5, 0.5, grid.shape),
            "illumination": rng.uniform(0, 255, grid.shape)}
    maps["slope"][0, 0] = np.nan
    open_loop = site_dispersion(DispersionConfig(gates=[]), grid, maps)
    np.testing.assert_array_equal(open_loop.p1, open_loop.p0)          # no HDA: p1 = p0
    cfg = DispersionConfig(gates=[{"altitude": 1000.0, "divert_range": 60.0}, {"altitude": 300.0, "divert_range": 20.0}])
    result = site_dispersion(cfg, grid, maps)
    info = summary(cfg, result, maps)
    assert info["mass_inside_zone"] == pytest.approx(info["mass_inside_zone_analytic"], rel=1e-12)
    assert info["mass_after_hda"] == pytest.approx(info["mass_inside_zone"], rel=1e-12)
    assert info["mass_outside_zone"] == pytest.approx(1.0 - info["mass_inside_zone"])
    assert info["mass_on_cells_without_data_with_hda"] == 0.0 < info["mass_on_cells_without_data_without_hda"]
    assert [g["adjacency_radius_m"] for g in info["gates"]] == pytest.approx([60.0, 20.0])
    q = info["quoted_encounters"]
    assert q["with_hda"]["p_slope_ge_5_deg"] < q["without_hda"]["p_slope_ge_5_deg"]
