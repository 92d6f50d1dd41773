"""Bound-only and unassessed modes: in the composite, read as bounds, never drawn as 'no elevation data'."""

import json

import numpy as np
import pytest
from test_run import site  # noqa: F401 (the fixture: a synthetic site's rasters and dispersions)

from landsafe.assessment.failure_maps import MODES, fit_description
from landsafe.assessment.plots import NODATA_COLOR, UNASSESSED_COLOR, panel_images
from landsafe.assessment.run import build_failure_maps, build_safety, safety_markdown, map_paths

#: 0 of 300 primary-stroke exceedances at every slope: the per-case bound model, estimate 0 and the
#: zero-failure bound as its 95 % bound
ZERO_BOUND = 1.0 - 0.05 ** (1.0 / 300)
MODELS = {
    "instability": {"kind": "cdf", "family": "lognormal", "params": {"mu": 3.3158, "sigma": 0.2081},
                    "n": 300, "ess": 180.0, "n_exceedances": 40, "bound": "upper95"},
    "primary_stroke": {"kind": "case_bounds", "bound_only": True, "n_exceedances": 0, "n": 300, "ess": 180.0,
                       "points": [[15.0, 0.0, ZERO_BOUND], [35.0, 0.0, ZERO_BOUND]],
                       "estimate": {"kind": "table", "slope_deg": [15.0, 35.0], "p": [0.0, 0.0]},
                       "upper": {"kind": "table", "slope_deg": [15.0, 35.0], "p": [ZERO_BOUND, ZERO_BOUND]}},
    "secondary_compression": {"kind": "trend", "a": 1.5e-3, "b": 0.1618, "n": 300, "ess": 180.0},
    "secondary_tension": {"kind": "none", "reason": "no campaign"},
    "ground_contact": {"kind": "clearance_normal", "mean": 0.523, "std": 0.0134, "units": "m", "n": 300},
}


@pytest.fixture
def chain(site):
    """The synthetic site of test_run (terrain hole in cell (0, 0), P1 all on a gentle cell) with MODELS."""
    tmp, terrain, models, disp = site
    for mode in MODES:
        models[mode].write_text(json.dumps({"group": "g", "lander": "RLL", "modes": {mode: MODELS[mode]}}))
    out = map_paths(tmp)
    res = build_failure_maps(terrain, models, out, tmp / "c.tif", lander="RLL", confidence=0.95,
                             thresholds=[0.005, 0.01], provenance={})
    return res, out, disp


def test_bound_only_mode_is_in_the_composite(chain):
    res, _, _ = chain
    s = res["summary"]
    assert s["bound_only"] == ["primary_stroke"] and "primary_stroke" in s["composite_modes"]
    assert "secondary_tension" not in s["composite_modes"] and "secondary_tension" in s["unfitted"]
    maps = res["maps"]
    ok = np.isfinite(maps["any"])
    # estimate 0 (none observed), bound the zero-failure bound, held beyond the tested 15-35 deg
    assert np.all(maps["primary_stroke"][ok] == 0.0) and np.allclose(maps["primary_stroke_upper"][ok], ZERO_BOUND)
    others = 1.0 - (1 - maps["instability"]) * (1 - maps["ground_contact"]) * (1 - maps["secondary_compression"])
    assert maps["any"][ok] == pytest.approx(others[ok], rel=1e-12)
    assert maps["any_upper"][ok] == pytest.approx(1.0 - (1.0 - others[ok]) * (1.0 - ZERO_BOUND), rel=1e-12)
    assert "no exceedance observed" in s["fits"]["primary_stroke"] and "N = 300 (ESS 180)" in s["fits"]["primary_stroke"]
    assert s["fits"]["instability"].startswith("lognormal fit")
    assert s["fits"]["secondary_compression"].startswith("trend") and s["fits"]["secondary_tension"].startswith("unassessed")


def test_bound_only_rows_read_as_lower_bounds_on_p_safe(chain):
    res, out, disp = chain
    rows, _ = build_safety(out, disp)
    by = {r["mode"]: r for r in rows}
    assert by["primary_stroke"]["p_fail_p1"] == 0.0
    assert by["primary_stroke"]["p_fail_upper_p1"] == pytest.approx(ZERO_BOUND, rel=1e-6)   # float32 maps
    md = safety_markdown(rows, "t", "RLL", res["summary"]["unfitted"], res["summary"]["bound_only"],
                         res["summary"]["fits"])
    line = next(ln for ln in md.splitlines() if ln.startswith("| Exceedance of primary strut stroke limit"))
    # P0: a quarter of the mass on the terrain hole (unassessed), P1: all on an assessed cell
    p0, p1 = (np.floor(1e4 * m * (1 - ZERO_BOUND)) / 1e2 for m in (0.75, 1.0))   # truncated, never rounded up
    assert f"| 75.00 / {p0:.2f} | 100.00 / {p1:.2f} |" in line and "bound only" in line
    assert f"| 0.00 / {np.ceil(1e4 * ZERO_BOUND) / 1e2:.2f} |" in line
    composite = next(ln for ln in md.splitlines() if ln.startswith("| Any failure")).split("|")
    est, lower = (float(v) for v in composite[2].split("/"))
    assert lower < est          # the composite's bound includes the stroke's zero-failure bound


def test_panels_never_draw_unassessed_as_no_elevation_data(chain):
    res, _, _ = chain
    s = res["summary"]
    panels = panel_images(res["maps"], [0.005, 0.01], s["fits"], unassessed=list(s["unfitted"]),
                          bound_only=s["bound_only"])
    rgba, title = panels["secondary_tension"]
    assert np.all(rgba == UNASSESSED_COLOR) and not np.any(np.all(rgba == NODATA_COLOR, axis=-1))
    assert "unassessed" in title
    # a mode with a model keeps the no-elevation-data colour for the terrain hole only
    rgba, title = panels["primary_stroke"]
    hole = np.all(rgba == NODATA_COLOR, axis=-1)
    assert hole.sum() == 25 and hole[0:5, 0:5].all()
    assert "bound only" in title and "N = 300" in title
    assert "lognormal fit" in panels["instability"][1] and "N = 300" in panels["ground_contact"][1]


def test_fit_description_names_kind_and_size():
    assert fit_description({"kind": "none", "reason": "x"}) == "unassessed: no failure model"
    text = fit_description({"kind": "trend", "a": 1e-3, "b": 0.1, "n": 250, "ess": 99.6, "n_exceedances": 4,
                            "bound": "upper95"})
    assert text == "trend a e^(bS) to upper95 points, 4 exceedances, N = 250 (ESS 100)"
