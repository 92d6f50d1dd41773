"""Every kind of failure model through failure_map at a non-default confidence, against eq. 8.1-8.7
written out; composite_map's rule; and what load_failure_model takes from and says about a file."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy import stats

from landsafe.assessment.failure_maps import TerrainLayers, composite_map, failure_map, load_failure_model

S = np.array([[4.0, 11.3, 22.0]])
SIG = np.array([[0.5, 1.2, 2.0]])
ETA = np.array([[9.0, 20.0, 40.0]])
R = np.array([[0.1, 0.3, 0.5]])
SIG_R = np.array([[0.02, 0.05, 0.03]])
TERRAIN = TerrainLayers(slope_deg=S, slope_sigma_deg=SIG, roughness_m=R, roughness_sigma_m=SIG_R, n_inliers=ETA)


def bounds(confidence):
    """Eq. 8.2: S -/+ sigma_S / sqrt(eta) t_c(eta - 1), the lower one clipped at 0."""
    half = SIG / np.sqrt(ETA) * stats.t.ppf(confidence, ETA - 1)
    return np.maximum(S - half, 0.0), S + half


@pytest.mark.parametrize("confidence", [0.9, 0.99])
@pytest.mark.parametrize("mode, model, closed", [
    ("instability", {"kind": "cdf", "family": "lognormal", "params": {"mu": 3.0, "sigma": 0.3}},
     lambda lo, up: stats.norm.cdf((np.log(up) - 3.0) / 0.3)),                                   # eq. 8.1
    ("instability", {"kind": "cdf", "family": "weibull", "params": {"k": 3.5, "lambda": 25.0}},
     lambda lo, up: 1.0 - np.exp(-((up / 25.0) ** 3.5))),
    ("instability", {"kind": "trend", "a": 2e-3, "b": 0.15}, lambda lo, up: 2e-3 * np.exp(0.15 * up)),
    ("primary_stroke", {"kind": "trend", "a": 5e-4, "b": 0.2}, lambda lo, up: 5e-4 * np.exp(0.2 * up)),   # eq. 8.3
    ("secondary_tension", {"kind": "trend", "a": 7e-3, "b": -0.14}, lambda lo, up: 7e-3 * np.exp(-0.14 * lo)),
    ("ground_contact", {"kind": "clearance_normal", "mean": 0.52, "std": 0.1},                   # eq. 8.4-8.7
     lambda lo, up: stats.norm.cdf(-(0.52 - R) / np.hypot(0.1, SIG_R))),
])
def test_failure_map_is_the_closed_form_at_the_slope_bound(mode, model, closed, confidence):
    lo, up = bounds(confidence)
    np.testing.assert_allclose(failure_map(mode, model, TERRAIN, confidence), closed(lo, up), rtol=1e-9)


def test_composite_is_one_minus_the_product_of_survivals():
    maps = {"a": np.array([0.1, 0.5, np.nan]), "b": np.array([0.2, 0.0, 0.3]), "c": np.array([1.0, 0.5, 0.3])}
    np.testing.assert_allclose(composite_map(maps, ["a", "b"]), [1 - 0.9 * 0.8, 0.5, np.nan])
    np.testing.assert_allclose(composite_map(maps), [1.0, 0.75, np.nan])
    with pytest.raises(ValueError, match="composite of no failure mode"):
        composite_map(maps, [])


def test_load_failure_model_takes_group_and_lander_from_the_file(tmp_path):
    path = tmp_path / "g.json"
    path.write_text(json.dumps({"group": "RLL-F-R-L", "lander": "RLL", "modes": {
        "primary_stroke": {"kind": "trend", "a": 1e-3, "b": 0.1},
        "secondary_tension": {"kind": "trend", "a": 1e-3, "b": -0.1, "group": "own", "lander": "LEM"}}}))
    model = load_failure_model(path, "primary_stroke")
    assert model == {"kind": "trend", "a": 1e-3, "b": 0.1, "group": "RLL-F-R-L", "lander": "RLL"}
    assert {k: load_failure_model(path, "secondary_tension")[k] for k in ("group", "lander")} == {
        "group": "own", "lander": "LEM"}                                   # the mode's own entries win
    with pytest.raises(ValueError, match=r"g\.json: no mode 'instability' \(has \['primary_stroke', "
                                         r"'secondary_tension'\]\)"):
        load_failure_model(path, "instability")


def test_load_failure_model_names_the_file_it_cannot_use(tmp_path):
    broken = tmp_path / "broken.json"
    broken.write_text("{not json")
    with pytest.raises(ValueError, match=r"cannot read failure model .*broken\.json"):
        load_failure_model(broken, "instability")
    empty = tmp_path / "empty.json"
    empty.write_text(json.dumps({"modes": None}))
    with pytest.raises(ValueError, match=r"empty\.json: no mode 'instability' \(has \[\]\)"):
        load_failure_model(empty, "instability")
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"modes": {"instability": {"kind": "cdf", "family": "gamma", "params": {}}}}))
    with pytest.raises(ValueError, match=r"failure model .*bad\.json"):
        load_failure_model(bad, "instability")
