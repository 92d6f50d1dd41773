"""The safety table follows the site, not the sample size (issue 22, "Done when").

Failure models built by the real statistics code (``build_failure_model``, MLE over touchdowns)
from synthetic touchdown sets of a 15-35 deg group: no failure at low slope, failures only at
25-35 deg, and every zero-failure bound <= 1 % (300 touchdowns: 1 - 0.05^(1/300) = 0.99 %). No
touchdown is simulated. Two small synthetic DTMs go through the real terrain characterisation
(eq. 7.1-7.13) and the real assessment (failure maps, eq. 1.3):

* flat and smooth: 1 deg tilt, 2 cm height noise -> P_fail without HDA <= 1.2 % for instability,
  ground contact and the primary stroke, estimate and 95 % bound;
* steep and rough: 24 deg tilt, 25 cm noise -> those rows larger.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from affine import Affine
from rasterio.crs import CRS

from landsafe.assessment.run import build_failure_maps, build_safety, map_paths
from landsafe.raster import write_array
from landsafe.stats.exceedance import clopper_pearson_upper
from landsafe.stats.failure_models import GroupTouchdowns, build_failure_model
from landsafe.terrain.characterize import characterize_array

MOON = CRS.from_proj4("+proj=stere +lat_0=-90 +lon_0=0 +k=1 +x_0=0 +y_0=0 +R=1737400 +units=m +no_defs").to_wkt()
PIXEL = 1.0                       # m
SIZE = 120                        # px: a 120 m DTM
FOOTPRINT = 5.6                   # m, the RLL pad circle (config/landers/rll.yaml)
PIX = Affine(PIXEL, 0.0, 0.0, 0.0, -PIXEL, float(SIZE))
CELL = Affine(10.0, 0.0, 0.0, 0.0, -10.0, float(SIZE))
SLOPES = (15, 20, 25, 30, 35)
N = 300
ZERO_BOUND = 1.0 - 0.05 ** (1.0 / N)
#: failures per 300 touchdowns at each slope: none below 25 deg; tension never
FAILURES = {"instability": (0, 0, 2, 10, 40), "primary_stroke": (0, 0, 0, 3, 12),
            "secondary_compression": (0, 0, 0, 0, 5), "secondary_tension": (0, 0, 0, 0, 0)}
MU_GC, SIGMA_GC = 0.523, 0.0134   # m, flat-ground belly clearance (the Table 8-6 scale)
GROUP = {"name": "SYN-C40-R-L", "lander": "RLL", "feature": "C40", "soil": "R", "gravity": "L",
         "slopes_deg": list(SLOPES), "clearance_case": "SYN-S00-F-S-L"}


def _mode_record(failed, w):
    p = float(np.sum(w[failed]) / np.sum(w))
    return {"status": "ok", "estimate": p, "upper_bound": clopper_pearson_upper(p, N, 0.95), "n": N,
            "n_exceeding": int(failed.sum()), "ess": float(np.sum(w) ** 2 / np.sum(w * w))}


def _group():
    rng = np.random.default_rng(22)
    records, touchdowns = [], []
    for k, s in enumerate(SLOPES):
        w = rng.uniform(0.5, 1.5, N)                  # importance weights of a mixture proposal (w <= 2)
        fails = {}
        for mode, counts in FAILURES.items():
            f = np.zeros(N, bool)
            f[rng.choice(N, counts[k], replace=False)] = True
            fails[mode] = f
        fails["any"] = np.logical_or.reduce(list(fails.values()))
        modes = {m: _mode_record(f, w) for m, f in fails.items() if m != "any"}
        joint = {**_mode_record(fails["any"], w),
                 "product_of_modes": 1 - np.prod([1 - modes[m]["estimate"] for m in modes])}
        records.append({"case": f"SYN-S{s:02d}-C40-R-L", "ess": modes["instability"]["ess"], "modes": modes,
                        "joint": joint})
        touchdowns.append(GroupTouchdowns(records[-1]["case"], float(s), w, fails))
    clearance = rng.normal(MU_GC, SIGMA_GC, N)
    flat = {"case": "SYN-S00-F-S-L", "n_samples": N, "ess": float(N), "distributions": {"ground_clearance": {
        "candidates": {"normal": {"status": "ok", "r": 0.99,
                                  "params": {"mu": float(clearance.mean()), "sigma": float(clearance.std())}}}}}}
    flat_td = GroupTouchdowns("SYN-S00-F-S-L", 0.0, np.ones(N), {}, clearance)
    return records, touchdowns, flat, flat_td


@pytest.fixture(scope="module")
def models(tmp_path_factory):
    records, touchdowns, flat, flat_td = _group()
    for rec in records:   # the premise: every zero-failure bound <= 1 %
        for m in rec["modes"].values():
            if m["n_exceeding"] == 0:
                assert m["upper_bound"] == pytest.approx(ZERO_BOUND) and m["upper_bound"] <= 0.01
    model = build_failure_model(GROUP, records, flat, {"curve_fit": "mle", "curve_bootstrap_samples": 100},
                                touchdowns, flat_td)
    path = tmp_path_factory.mktemp("models") / "SYN-C40-R-L.json"
    path.write_text(json.dumps(model))
    return model, path


def _site(tmp, tilt_deg: float, noise_m: float, seed: int):
    rng = np.random.default_rng(seed)
    x = np.arange(SIZE) * PIXEL
    z = np.tan(np.radians(tilt_deg)) * x[None, :] + rng.normal(0.0, noise_m, (SIZE, SIZE))
    layers = characterize_array(z, PIXEL, FOOTPRINT, degrees=True)
    paths = {}
    for name, arr in layers.items():
        paths[name] = tmp / f"{name}.tif"
        write_array(paths[name], arr, crs_wkt=MOON, transform=PIX, provenance={}, units="1", description=name)
    p0 = np.full((SIZE // 10, SIZE // 10), 1.0 / (SIZE // 10) ** 2)   # P0 uniform over the DTM
    disp = {}
    for name in ("p0", "p1"):
        disp[name] = tmp / f"{name}.tif"
        write_array(disp[name], p0, crs_wkt=MOON, transform=CELL, provenance={}, units="1", description=name,
                     dtype="float64")
    return paths, disp, layers


def _safety(tmp, model_path, tilt, noise, seed):
    terrain, disp, layers = _site(tmp, tilt, noise, seed)
    out = map_paths(tmp)
    modes = ("instability", "ground_contact", "primary_stroke", "secondary_compression", "secondary_tension")
    res = build_failure_maps(terrain, {m: model_path for m in modes}, out, tmp / "classes.tif", lander="RLL",
                             confidence=0.95, thresholds=[0.005, 0.01], provenance={})
    rows, _ = build_safety(out, disp)
    return {r["mode"]: r for r in rows}, res["summary"], layers


def test_the_failure_models_are_site_free_inputs(models):
    model, _ = models
    m = model["modes"]
    assert m["instability"]["fit"] == m["primary_stroke"]["fit"] == "mle"
    assert m["secondary_tension"]["kind"] == "case_bounds" and m["secondary_tension"]["bound_only"]
    assert m["ground_contact"]["upper"]["kind"] == "clearance_box"
    assert model["joint"]["kind"] in ("trend", "case_bounds")


def test_flat_smooth_site_is_safe_and_a_rough_steep_site_is_not(models, tmp_path):
    _, path = models
    (tmp_path / "flat").mkdir()
    (tmp_path / "rough").mkdir()
    flat, summary, layers = _safety(tmp_path / "flat", path, 1.0, 0.02, 1)
    assert np.nanmedian(layers["slope"]) == pytest.approx(1.0, abs=0.3)       # the DTM is what it says
    rough, _, layers_r = _safety(tmp_path / "rough", path, 24.0, 0.25, 2)
    assert np.nanmedian(layers_r["slope"]) == pytest.approx(24.0, abs=1.5)
    assert "joint" in summary["composite_rule"] or "P_joint" in summary["composite_rule"]
    for mode in ("instability", "ground_contact", "primary_stroke"):
        f, r = flat[mode], rough[mode]
        # the flat site: no failure at low slope, bounds <= 1 % -> at most 1.2 %, estimate and 95 % bound
        assert f["p_fail_p0"] <= f["p_fail_upper_p0"] <= 0.012, mode
        # the rough, steep site: larger rows, estimate and bound
        assert r["p_fail_p0"] > f["p_fail_p0"] and r["p_fail_upper_p0"] > f["p_fail_upper_p0"], mode
        assert r["p_safe_lower_p0"] < f["p_safe_lower_p0"], mode
    # the composite follows too
    assert rough["any"]["p_fail_upper_p0"] > flat["any"]["p_fail_upper_p0"]
    assert flat["any"]["p_fail_p0"] <= flat["any"]["p_fail_upper_p0"]
