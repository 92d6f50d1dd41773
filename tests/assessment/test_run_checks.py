"""The assessment stage's input checks, class rule and fit descriptions: what a wrong input is
told, which class a probability falls in, what the "failure model" column says."""

from __future__ import annotations

import numpy as np
import pytest
from affine import Affine
from test_run import CELL, MOON_SPS, PIX, site  # noqa: F401 (the fixture: a synthetic site)

from landsafe.assessment.failure_maps import MODES, classify, fit_description
from landsafe.assessment.run import build_failure_maps, build_safety, read_terrain, map_paths
from landsafe.assessment.safety import CellAggregate, landing_safety
from landsafe.raster import write_array


def test_classes_of_fig_8_9_at_and_between_the_thresholds():
    p = np.array([0.0, 0.005, 0.0050001, 0.01, 0.2, np.nan])
    np.testing.assert_array_equal(classify(p, [0.005, 0.01]), [1, 1, 2, 2, 3, 0])  # P <= threshold: below it
    np.testing.assert_array_equal(classify(p, [0.01]), [1, 1, 1, 1, 2, 0])           # one threshold: two classes
    for bad in ([], [0.01, 0.01], [0.01, 0.005], [[0.005, 0.01]]):
        with pytest.raises(ValueError, match="strictly increasing"):
            classify(p, bad)


@pytest.mark.parametrize("model, text", [
    ({"kind": "none", "reason": "x"}, "unassessed: no failure model"),
    ({"kind": "clearance_normal", "mean": 0.5, "std": 0.1, "case": "RLL-S00-F-S-L", "n": 500, "ess": 140.4},
     "normal clearance fit of RLL-S00-F-S-L, N = 500 (ESS 140)"),
    ({"kind": "clearance_normal", "mean": 0.5, "std": 0.1}, "normal clearance fit of the flat case"),
    ({"kind": "cdf", "family": "weibull", "bound": "nominal", "n_exceedances": 12, "n": 300},
     "weibull fit to nominal points, 12 exceedances, N = 300"),
    ({"kind": "cdf"}, " fit to upper95 points, ? exceedances"),
    ({"kind": "trend", "bound_only": True, "n": 300, "ess": 180.0},
     "bound only: trend a e^(bS) to zero-failure bounds, no exceedance observed, N = 300 (ESS 180)"),
])
def test_fit_description_of_every_kind(model, text):
    assert fit_description(model) == text


def _write(path, data, transform):
    write_array(path, data, crs_wkt=MOON_SPS, transform=transform, provenance={}, units="1", description="x",
                dtype="float64")


@pytest.mark.parametrize("shift", [Affine.translation(2, 0), Affine.identity()])
def test_a_terrain_raster_off_the_slope_grid_is_named(site, shift):
    tmp, terrain, _, _ = site
    n = 40 if shift != Affine.identity() else 39                 # shifted by a pixel, or one row short
    _write(tmp / "moved.tif", np.zeros((n, 40)), PIX @ shift)
    with pytest.raises(ValueError, match=r"raster .*moved\.tif is not on the grid of .*slope\.tif: shape"):
        read_terrain({**terrain, "roughness": tmp / "moved.tif"})


def test_an_impossible_dispersion_names_both_files(site):
    tmp, terrain, models, disp = site
    out = map_paths(tmp)
    build_failure_maps(terrain, models, out, tmp / "classes.tif", lander="RLL", confidence=0.95,
                       thresholds=[0.005, 0.01], provenance={})
    _write(tmp / "p_big.tif", np.full((8, 8), 0.05), CELL)      # sums to 3.2
    with pytest.raises(ValueError, match=r"dispersion .*p_big\.tif with failure map .*failure_instability\.tif: "
                                         r"landing probabilities sum to 3\.2 > 1"):
        build_safety({"instability": out["instability"]}, {"p0": tmp / "p_big.tif"})


def test_negative_landing_probability_is_refused_with_its_value():
    cells = CellAggregate(np.zeros((1, 2)), np.ones((1, 2)))
    with pytest.raises(ValueError, match=r"finite and >= 0 \(min \S*-0\.1"):
        landing_safety(np.array([[0.5, -0.1]]), cells)
    res = landing_safety(np.array([[0.5, -1e-13]]), cells)       # round-off of the transition product
    assert (res.p_safe, res.p_fail, res.p_nodata) == (0.5, 0.0, 0.0) and res.p_outside == pytest.approx(0.5)
