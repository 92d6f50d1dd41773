"""What the simulate_shard / aggregate rules call, in-process: run_case_shard, the real-simulator
closure, the touchdown-position radius and the provenance attributes of a case file."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest

from landsafe.campaigns.aggregate import case_provenance_attrs, file_sha256
from landsafe.campaigns.cases import parse_case
from landsafe.campaigns.config import SamplingConfig
from landsafe.campaigns.proposal import Proposal
from landsafe.campaigns.sampling import ranges_si, sample_conditions
from landsafe.campaigns.shards import SampleResult, position_radius, run_case_shard, touchdown_simulator
from landsafe.lander import load_lander_spec
from landsafe.terrain.features import PikeCrater

RLL = Path(__file__).resolve().parents[2] / "config" / "landers" / "rll.yaml"
MEASURES = {"primary_stroke": ("m", "maximum primary strut stroke (eq. 6.14)")}


def _echo(cond):
    """A stand-in simulator whose measure is its own input, so the conditions can be read back."""
    return SampleResult("stable", "", {"primary_stroke": cond["v_vertical"] + 10.0 * cond["x_offset"]})


def test_position_radius_is_the_features_zone_of_influence():
    spec = load_lander_spec(RLL)
    assert position_radius(parse_case("RLL-S10-F-R-L"), spec) == 0.0
    crater = PikeCrater(diameter=4.0)
    assert position_radius(parse_case("RLL-S10-C40-R-L"), spec) == pytest.approx(
        crater.radius_of_influence + spec.footprint_diameter / 2)


@pytest.mark.parametrize("case", ["RLL-S10-F-R-L", "RLL-S20-C40-R-L"])
def test_run_case_shard_samples_its_slice_of_the_case(case):
    sampling = {"n_samples": 10, "shard_size": 4}
    ds = run_case_shard(case, 1, 5, sampling, RLL, simulate=_echo, measures=MEASURES)
    idx = [4, 5, 6, 7]                                            # shard 1 of size 4
    assert ds["sample"].values.tolist() == idx
    radius = position_radius(parse_case(case), load_lander_spec(RLL))
    assert ds.attrs["position_radius_m"] == radius
    box = ranges_si(SamplingConfig().ranges)
    expect = sample_conditions(5, case, idx, box, radius, Proposal.from_sampling(SamplingConfig(), box))
    for name, values in expect.items():
        np.testing.assert_array_equal(ds[name].values, values, err_msg=name)
    np.testing.assert_array_equal(ds["primary_stroke"].values, expect["v_vertical"] + 10.0 * expect["x_offset"])
    offsets = np.hypot(ds["x_offset"].values, ds["y_offset"].values)
    assert np.all(offsets <= radius) and (radius == 0.0 or offsets.max() > 0.0)
    # the last shard is the remainder
    assert run_case_shard(case, 2, 5, sampling, RLL, simulate=_echo, measures=MEASURES).sizes["sample"] == 2


def test_run_case_shard_defaults_to_the_real_simulator_with_the_touchdown_settings():
    """No simulator given: each sample is simulate_touchdown on the case's plane, soil and gravity
    with the ``touchdown`` settings (short runs: t_max 0.05 s)."""
    from landsafe.touchdown import MEASURES as TD_MEASURES, TouchdownConditions, simulate_touchdown
    from landsafe.touchdown.config import TouchdownConfig
    from landsafe.touchdown.terrain import plane_terrain

    settings = {"t_max": 0.05, "dt": 1e-3}
    ds = run_case_shard("RLL-S12-F-S-L", 0, 5, {"n_samples": 2, "shard_size": 2}, RLL, touchdown=settings)
    assert set(TD_MEASURES) <= set(ds.data_vars)
    spec, terrain = load_lander_spec(RLL), plane_terrain(12)
    for i in range(2):
        cond = {k: float(ds[k].values[i]) for k in ("v_vertical", "v_horizontal", "azimuth", "roll", "pitch", "yaw")}
        ref = simulate_touchdown(spec, terrain, TouchdownConditions(**cond), soil="S", gravity="L",
                                 settings=TouchdownConfig(**settings))
        for name in TD_MEASURES:
            np.testing.assert_equal(float(ds[name].values[i]), ref.measures[name], err_msg=name)


def test_run_case_shard_reports_to_the_logger_it_is_given(caplog):
    """The rule's per-case logger gets the shard line and every failed sample."""
    import logging

    def fails(cond):
        return SampleResult("failed", "diverged", {"primary_stroke": float("nan")})

    logger = logging.getLogger("landsafe.test.case_shard")
    with caplog.at_level(logging.INFO, logger="landsafe.test.case_shard"):
        run_case_shard("RLL-S10-F-R-L", 0, 5, {"n_samples": 4, "shard_size": 2}, RLL, simulate=fails,
                       measures=MEASURES, logger=logger)
    mine = [r.getMessage() for r in caplog.records if r.name == "landsafe.test.case_shard"]
    assert "case RLL-S10-F-R-L shard 0: samples 0..1, position radius 0.000 m" in mine
    assert "sample 0 failed: diverged" in mine and "sample 1 failed: diverged" in mine


def test_run_case_shard_needs_the_measures_of_an_injected_simulator():
    with pytest.raises(ValueError, match="measures"):
        run_case_shard("RLL-S10-F-R-L", 0, 5, {"n_samples": 4, "shard_size": 4}, RLL, simulate=_echo)


def test_touchdown_simulator_runs_the_case_terrain_soil_and_gravity():
    from landsafe.touchdown import MEASURES as TD_MEASURES, TouchdownConditions, simulate_touchdown
    from landsafe.touchdown.config import TouchdownConfig
    from landsafe.touchdown.terrain import plane_terrain

    spec = load_lander_spec(RLL)
    settings = {"t_max": 0.3, "dt": 1e-3}
    simulate, measures = touchdown_simulator(parse_case("RLL-S12-F-S-L"), spec, settings)
    assert measures == {k: (v[0], v[1]) for k, v in TD_MEASURES.items()}
    cond = dict(v_vertical=2.0, v_horizontal=0.5, azimuth=0.3, roll=0.2, pitch=0.01, yaw=0.0)
    got = simulate(cond)
    ref = simulate_touchdown(spec, plane_terrain(12), TouchdownConditions(**cond), soil="S", gravity="L",
                             settings=TouchdownConfig(**settings))
    assert got.status == ref.status and got.status != "failed"
    np.testing.assert_equal(got.measures, ref.measures)  # NaN (never at rest) equals NaN
    # a different slope gives a different run: the closure used the case's terrain
    other = simulate_touchdown(spec, plane_terrain(0), TouchdownConditions(**cond), soil="S", gravity="L",
                               settings=TouchdownConfig(**settings))
    assert other.measures["max_tilt"] != got.measures["max_tilt"]


def test_case_provenance_attrs():
    ranges = {"yaw": [-5, 5], "v_vertical": [1, 3]}
    config = {"run": {"seed": 7}, "sampling": {"n_samples": 12, "shard_size": 5, "ranges": ranges},
              "touchdown": {"dt": 1e-3}}
    scope, attrs = case_provenance_attrs("RLL-S20-C40-S-L", config, RLL)
    sha = file_sha256(RLL)
    assert len(sha) == 64 and sha == hashlib.sha256(RLL.read_bytes()).hexdigest()
    # the hash scope: what the samples depend on, never the shard size
    assert scope == {"run": {"seed": 7}, "sampling": {"n_samples": 12, "ranges": ranges},
                     "touchdown": {"dt": 1e-3}, "lander_spec_sha256": sha}
    spec = load_lander_spec(RLL)
    assert attrs == {
        "case_id": "RLL-S20-C40-S-L", "lander": "RLL", "slope_deg": 20,
        "terrain": "20 deg plane, Pike crater, diameter 4 m", "feature": "C40", "soil": "S", "gravity": "L",
        "sampling_ranges": '{"v_vertical": [1, 3], "yaw": [-5, 5]}',              # sorted keys: a stable hash
        "sampling_ranges_units": "m s-1 (velocities), deg (angles)", "n_samples": 12,
        "position_radius_m": pytest.approx(position_radius(parse_case("RLL-S20-C40-S-L"), spec), rel=1e-15),
        "lander_spec": str(RLL), "lander_spec_sha256": sha,
        "config_hash_scope": "run.seed, sampling (without shard_size), touchdown, lander spec",
        "Conventions": "CF-1.10"}
    no_touchdown = {k: v for k, v in config.items() if k != "touchdown"}
    flat_scope, flat = case_provenance_attrs("RLL-S00-F-R-L", no_touchdown, RLL)
    assert flat_scope["touchdown"] == {}
    assert flat["terrain"] == "0 deg plane, flat plane" and flat["position_radius_m"] == 0.0


def test_run_case_shard_warns_with_the_case_and_its_dimensions(caplog):
    import logging

    with caplog.at_level(logging.WARNING, logger="landsafe"):
        ds = run_case_shard("RLL-S20-C40-R-L", 0, 5, SamplingConfig(n_samples=300, shard_size=2), RLL,
                            simulate=_echo, measures=MEASURES)
    assert ds.sizes["sample"] == 2
    # a feature case samples 8 dimensions: 300 < 4 * 2^8 (eq. 6.11)
    assert "case RLL-S20-C40-R-L" in caplog.text and "k = 8" in caplog.text
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="landsafe"):
        run_case_shard("RLL-S20-F-R-L", 0, 5, {"n_samples": 300, "shard_size": 2}, RLL, simulate=_echo,
                       measures=MEASURES)
    assert "eq. 6.11" not in caplog.text                          # 6 dimensions: 300 >= 4 * 2^6


def test_touchdown_simulator_puts_the_feature_under_the_lander():
    from landsafe.touchdown import TouchdownConditions, simulate_touchdown
    from landsafe.touchdown.config import TouchdownConfig
    from landsafe.touchdown.terrain import feature_terrain, plane_terrain

    spec = load_lander_spec(RLL)
    settings = {"t_max": 0.3, "dt": 1e-3}
    simulate, _ = touchdown_simulator(parse_case("RLL-S05-C40-R-L"), spec, settings)
    cond = dict(v_vertical=2.0, v_horizontal=0.3, azimuth=0.0, roll=0.0, pitch=0.0, yaw=0.0, x_offset=1.9)
    got = simulate(cond)
    on_crater = simulate_touchdown(spec, feature_terrain(PikeCrater(diameter=4.0), 5), TouchdownConditions(**cond),
                                   soil="R", gravity="L", settings=TouchdownConfig(**settings))
    on_plane = simulate_touchdown(spec, plane_terrain(5), TouchdownConditions(**cond), soil="R", gravity="L",
                                  settings=TouchdownConfig(**settings))
    np.testing.assert_equal(got.measures, on_crater.measures)
    assert got.measures["max_tilt"] != on_plane.measures["max_tilt"]
