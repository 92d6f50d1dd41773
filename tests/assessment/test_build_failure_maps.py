"""build_failure_maps' summary and raster tags on the synthetic site of test_run: the landing-zone
class shares, the groups and fit texts, the confidence it passes on, and a site without models."""

from __future__ import annotations

import json

import numpy as np
import pytest
import rasterio
from test_run import site  # noqa: F401 (the fixture: 40 x 40 pixels of 2 m from x 1000, y -2000)

from landsafe.assessment.failure_maps import MODES, classify, failure_map
from landsafe.assessment.run import build_failure_maps, read_terrain, map_paths

THRESHOLDS = [0.005, 0.01]


def _build(tmp, terrain, models, **kw):
    out = map_paths(tmp)
    kw = {"confidence": 0.95, **kw}
    res = build_failure_maps(terrain, models, out, tmp / "classes.tif", lander="RLL", thresholds=THRESHOLDS,
                             provenance={"config_hash": "abc"}, **kw)
    return res, out


def _shares(cls):
    return {k: float(np.mean(cls == k)) for k in range(len(THRESHOLDS) + 2)}


@pytest.mark.parametrize("zone, rows, cols", [
    ({"center": [1020.0, -2020.0], "size": 20.0}, slice(5, 15), slice(5, 15)),   # 20 m square: 10 x 10 pixels
    ({"center": None, "size": 12.0}, slice(17, 23), slice(17, 23)),               # DTM centre (1040, -2040)
])
def test_class_shares_over_the_dtm_and_the_landing_zone(site, zone, rows, cols):
    tmp, terrain, models, _ = site
    res, _ = _build(tmp, terrain, models, landing_zone=zone)
    assert res["window"] == (rows, cols)
    for name, m in res["maps"].items():
        cls = classify(m, THRESHOLDS)
        assert res["summary"]["classes"][name] == pytest.approx(_shares(cls)), name
        assert res["summary"]["classes_landing_zone"][name] == pytest.approx(_shares(cls[rows, cols])), name
    # the zone sees a different part of the slope ramp than the whole DTM
    assert res["summary"]["classes_landing_zone"]["any"] != res["summary"]["classes"]["any"]


def test_summary_groups_fits_and_raster_tags(site):
    tmp, terrain, models, _ = site
    res, out = _build(tmp, terrain, models, confidence=0.99)
    s = res["summary"]
    assert s["groups"] == {m: "g" for m in MODES}
    assert s["composite_modes"] == list(MODES) and s["unfitted"] == {} and s["bound_only"] == []
    # one file per mode: no joint slope-mode curve, so the composite is the product rule, said so
    assert s["fits"]["any"] == "product of 5 modes" and s["composite_rule"].startswith("1 - prod(1 - P_mode)")
    # the confidence reaches every map (eq. 8.2 at 99 %)
    layers, _ = read_terrain(terrain)
    model = json.loads(models["instability"].read_text())["modes"]["instability"]
    np.testing.assert_array_equal(res["maps"]["instability"], failure_map("instability", model, layers, 0.99))
    assert not np.allclose(res["maps"]["instability"], failure_map("instability", model, layers, 0.95),
                           equal_nan=True)
    with rasterio.open(out["instability"]) as src:
        tags = src.tags()
    assert {k: tags[k] for k in ("config_hash", "failure_mode", "failure_model_group", "confidence", "lander")} == {
        "config_hash": "abc", "failure_mode": "instability", "failure_model_group": "g", "confidence": "0.99",
        "lander": "RLL"}
    with rasterio.open(out["any"]) as src:
        tags, band = src.tags(), src.tags(1)
    assert tags["failure_mode"] == "any" and tags["composite_modes"] == ",".join(MODES)
    assert tags["composite_rule"] == s["composite_rule"] and "independent" in tags["composite_rule"]
    assert band["units"] == "1" and band["description"].startswith("P_fail | land in pixel (estimate): ")
    with rasterio.open(out["any_upper"]) as src:
        assert src.tags()["estimate"] == "upper"
        assert src.tags(1)["description"].startswith("P_fail | land in pixel (95 % upper bound): ")
    with rasterio.open(tmp / "classes.tif") as src:
        tags, band = src.tags(), src.tags(1)
    assert band["units"] == "1" and band["description"].startswith("Fig. 8-9 class of the composite")
    assert tags["class_thresholds"] == "[0.005, 0.01]" and tags["config_hash"] == "abc"
    assert res["grid"].data.shape == (40, 40) and res["grid"].attrs["source"].endswith("slope.tif")


def test_bound_only_and_unfitted_modes_in_the_summary(site):
    tmp, terrain, models, _ = site
    for mode in MODES:
        doc = json.loads(models[mode].read_text())
        if mode == "primary_stroke":
            doc["modes"][mode].update(bound_only=True, n_exceedances=0)
        if mode == "secondary_tension":  # unfitted, even if marked bound-only
            doc["modes"][mode] = {"kind": "none", "reason": "no campaign", "bound_only": True}
        models[mode].write_text(json.dumps(doc))
    s = _build(tmp, terrain, models)[0]["summary"]
    assert s["bound_only"] == ["primary_stroke"] and s["unfitted"] == {"secondary_tension": "no campaign"}
    assert s["composite_modes"] == [m for m in MODES if m != "secondary_tension"]
    assert s["fits"]["any"] == "product of 4 modes"


def test_a_site_without_any_model_is_unassessed_everywhere(site):
    tmp, terrain, models, _ = site
    for mode in MODES:
        models[mode].write_text(json.dumps({"group": "g", "lander": "RLL", "modes": {mode: {"kind": "none"}}}))
    res, out = _build(tmp, terrain, models)
    assert np.isnan(res["maps"]["any"]).all() and res["maps"]["any"].shape == (40, 40)
    s = res["summary"]
    assert s["composite_modes"] == [] and s["fits"]["any"] == "unassessed: no failure model"
    assert s["unfitted"] == {m: "" for m in MODES}
    assert s["classes"]["any"] == {0: 1.0, 1: 0.0, 2: 0.0, 3: 0.0}
    with rasterio.open(tmp / "classes.tif") as src:
        assert (src.read(1) == 0).all()
