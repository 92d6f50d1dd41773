"""Failure maps of 8.2 on synthetic terrain rasters; composite and Fig. 8-9 classes."""

import json

import numpy as np
import pytest
from scipy import stats

from landsafe.assessment.failure_maps import (
    MODES,
    TerrainLayers,
    classify,
    composite_map,
    failure_map,
    failure_maps,
    load_failure_model,
)
from landsafe.assessment.stroke import stroke_exceedance_probability

THESIS_MODELS = {
    "instability": {"kind": "cdf", "family": "lognormal", "params": {"mu": 3.3158, "sigma": 0.2081},
                    "slope_unit": "deg"},
    "primary_stroke": {"kind": "trend", "a": 5.4e-5, "b": 0.2369, "slope_unit": "deg"},
    "secondary_compression": {"kind": "trend", "a": 1.5e-3, "b": 0.1618, "slope_unit": "deg"},
    "secondary_tension": {"kind": "trend", "a": 7.4e-3, "b": -0.1414, "slope_unit": "deg"},
    "ground_contact": {"kind": "clearance_normal", "mean": 0.523, "std": 0.0134, "units": "m"},
}


def terrain(slope, rough, sigma_s=1.2, sigma_r=0.05, eta=20):
    slope = np.asarray(slope, float)
    return TerrainLayers(slope, np.full_like(slope, sigma_s), np.asarray(rough, float),
                         np.full_like(slope, sigma_r), np.full_like(slope, eta))


def test_maps_reproduce_worked_examples_per_pixel():
    t = terrain([[11.3, 0.0], [np.nan, 30.0]], [[0.45, 0.0], [0.1, np.nan]])
    maps = failure_maps(THESIS_MODELS, t)
    assert maps["instability"][0, 0] == pytest.approx(2.1e-5, rel=0.05)
    assert maps["secondary_compression"][0, 0] == pytest.approx(0.010, abs=5e-4)
    assert maps["ground_contact"][0, 0] == pytest.approx(0.078, abs=0.0015)
    assert np.isnan(maps["instability"][1, 0]) and not np.isnan(maps["ground_contact"][1, 0])
    comp = composite_map(maps)
    assert np.isnan(comp[1, 0]) and np.isnan(comp[1, 1])  # nodata in any mode -> nodata
    expected = 1 - np.prod([1 - maps[m][0, 0] for m in MODES])
    assert comp[0, 0] == pytest.approx(expected)
    assert comp[0, 0] >= max(maps[m][0, 0] for m in MODES)


def test_composite_monotone_in_slope_and_roughness():
    s = np.linspace(0, 35, 36)[None, :].repeat(3, 0)
    r = np.array([0.0, 0.2, 0.4])[:, None].repeat(36, 1)
    comp = composite_map(failure_maps(THESIS_MODELS, terrain(s, r, sigma_s=0.5)))
    assert np.all(np.diff(comp, axis=0) > 0)            # rougher -> worse
    assert np.all(np.diff(comp[:, 10:], axis=1) > 0)    # steeper -> worse where strokes dominate


def test_unfitted_mode_is_unassessed():
    t = terrain([[5.0]], [[0.1]])
    m = failure_map("instability", {"kind": "none", "reason": "no failures"}, t)
    assert np.isnan(m).all()


def test_hazard_free_floor():
    t = terrain(np.zeros((4, 4)), np.zeros((4, 4)), sigma_s=0.0, sigma_r=0.0)
    maps = failure_maps(THESIS_MODELS, t)
    assert np.all(maps["instability"] == 0.0)
    assert np.allclose(maps["primary_stroke"], 5.4e-5)
    assert np.allclose(maps["secondary_tension"], 7.4e-3)
    assert np.allclose(maps["ground_contact"], 0.0, atol=1e-300)
    assert np.allclose(maps["secondary_tension"], stroke_exceedance_probability(0.0, 7.4e-3, -0.1414))


def test_classes_fig_8_9():
    p = np.array([0.0, 0.005, 0.0051, 0.010, 0.0100001, 1.0, np.nan])
    assert classify(p, [0.005, 0.010]).tolist() == [1, 1, 2, 2, 3, 3, 0]
    with pytest.raises(ValueError, match="increasing"):
        classify(p, [0.01, 0.005])


def test_model_json_validation(tmp_path):
    path = tmp_path / "RLL-C40-R-L.json"
    path.write_text(json.dumps({"group": "RLL-C40-R-L", "modes": THESIS_MODELS}))
    assert load_failure_model(path, "instability")["params"]["mu"] == 3.3158
    bad = dict(THESIS_MODELS, primary_stroke={"kind": "trend", "a": 1e-3})
    path.write_text(json.dumps({"group": "g", "modes": bad}))
    with pytest.raises(ValueError, match=r"primary_stroke.*missing key 'b'"):
        load_failure_model(path, "primary_stroke")
    with pytest.raises(ValueError, match="no mode 'foo'"):
        load_failure_model(path, "foo")
    with pytest.raises(ValueError, match="kind 'clearance_normal' cannot be mapped"):
        failure_map("instability", THESIS_MODELS["ground_contact"], terrain([[1.0]], [[0.0]]))
    with pytest.raises(ValueError, match="kind 'cdf' cannot be mapped"):
        failure_map("secondary_tension", THESIS_MODELS["instability"], terrain([[1.0]], [[0.0]]))


def test_bound_only_instability_trend_is_evaluated_at_s_ub():
    """No unstable touchdown observed: the trend of the zero-failure bounds, at the upper slope bound (eq. 8.2)."""
    model = {"kind": "trend", "a": 0.01, "b": 0.02, "bound_only": True}
    lay = TerrainLayers(np.array([[11.3]]), np.array([[1.2]]), np.array([[0.1]]), np.array([[0.01]]),
                        np.array([[20.0]]))
    s_ub = 11.3 + 1.2 / np.sqrt(20) * stats.t.ppf(0.95, 19)   # 11.76 deg (8.2.1)
    assert failure_map("instability", model, lay)[0, 0] == pytest.approx(0.01 * np.exp(0.02 * s_ub), rel=1e-12)


def test_terrain_shapes_checked():
    with pytest.raises(ValueError, match="differ in shape"):
        TerrainLayers(np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((2, 3)), np.zeros((2, 2)), np.zeros((2, 2)))


def test_zone_window_matches_dispersion_convention():
    from affine import Affine

    from landsafe.raster import zone_window

    t = Affine(2.0, 0.0, 1000.0, 0.0, -2.0, 2000.0)
    assert zone_window(t, (2500, 2500), None, 1000.0) == (slice(1000, 1500), slice(1000, 1500))
    assert zone_window(t, (2500, 2500), (1100.0, 1900.0), 100.0) == (slice(25, 75), slice(25, 75))
    for centre, size in ((None, 1e6), ((-5000.0, 0.0), 100.0)):   # the config check refuses these sites first
        with pytest.raises(ValueError, match="leaves the 100 x 100 px raster"):
            zone_window(t, (100, 100), centre, size)
