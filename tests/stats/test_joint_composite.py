""""Any failure" counted per touchdown against the product rule 1 - prod(1 - P_m) (issue 22 item 4).

Toy campaigns of the real sampling shell and weights (as tests/stats/test_known_answer_chain.py):
with U = F_vv(v_v) uniform under the weighted law, instability fails when U <= p and the primary
stroke when U <= p too (the same touchdowns: perfectly correlated), or when an independent
uniform U' = F_az(azimuth) <= p (independent modes). The joint composite must equal the single
mode's value in the first case, where the product overstates it, and agree with the product in
the second. Checked on the case records, on the fitted joint curve and on the composite map.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from landsafe.assessment.failure_maps import TerrainLayers, composite_map, failure_maps, joint_composite, failure_map
from landsafe.campaigns.aggregate import aggregate_shards
from landsafe.campaigns.config import SamplingConfig
from landsafe.campaigns.sampling import ranges_si, sample_conditions
from landsafe.campaigns.shards import SampleResult, run_shard
from landsafe.lander import load_lander_spec
from landsafe.stats.case_statistics import case_statistics, lander_limits
from landsafe.stats.failure_models import build_failure_model, campaign_touchdowns

RANGES = ranges_si(SamplingConfig().ranges)
LIMITS = lander_limits(load_lander_spec(Path(__file__).resolve().parents[2] / "config" / "landers" / "rll.yaml"))
SLOPES = (10, 20, 30)
N = 3000
P = {10: 0.05, 20: 0.10, 30: 0.20}
MEASURES = {k: ("m", k) for k in ("stability_distance", "ground_clearance", "primary_stroke", "secondary_tension",
                                  "secondary_compression")}
GROUP = {"name": "TOY-F-R-L", "lander": "RLL", "feature": "F", "soil": "R", "gravity": "L",
         "slopes_deg": list(SLOPES)}


def _ncdf(x, mean, sd):
    return 0.5 * math.erfc(-(x - mean) / (sd * math.sqrt(2.0)))


def _u_vv(v):
    lo, hi = RANGES["v_vertical"]
    return (_ncdf(v, 2.0, 1 / 3) - _ncdf(lo, 2.0, 1 / 3)) / (_ncdf(hi, 2.0, 1 / 3) - _ncdf(lo, 2.0, 1 / 3))


def _u_az(a):
    return (a + math.pi) / (2.0 * math.pi)


def campaign(slope: int, correlated: bool):
    p = P[slope]

    def simulate(c):
        u = _u_vv(c["v_vertical"])
        u2 = u if correlated else _u_az(c["azimuth"])
        return SampleResult("stable", "", {"stability_distance": u - p, "ground_clearance": 0.5,
                                           "primary_stroke": LIMITS["primary_stroke"] * (1 + p - u2),
                                           "secondary_tension": 0.0, "secondary_compression": 0.0})

    case = f"TOY-S{slope:02d}-F-R-L"
    idx = list(range(N))
    ds = aggregate_shards([run_shard(sample_conditions(5, case, idx, RANGES), idx, simulate, MEASURES)], N, RANGES)
    ds.attrs["case_id"] = case
    return ds


@pytest.fixture(scope="module", params=["correlated", "independent"])
def group(request):
    correlated = request.param == "correlated"
    data = [campaign(s, correlated) for s in SLOPES]
    records = [case_statistics(ds, LIMITS) for ds in data]
    touchdowns = [campaign_touchdowns(ds, rec) for ds, rec in zip(data, records)]
    model = build_failure_model(GROUP, records, None, {"curve_fit": "mle", "curve_bootstrap_samples": 50},
                                touchdowns)
    return correlated, records, model


def _se(p, ess):
    return math.sqrt(p * (1 - p) / ess)


def test_case_records_joint_against_product(group):
    correlated, records, _ = group
    for rec, s in zip(records, SLOPES):
        inst, stroke = rec["modes"]["instability"]["estimate"], rec["modes"]["primary_stroke"]["estimate"]
        joint, product = rec["joint"]["estimate"], rec["joint"]["product_of_modes"]
        assert product == pytest.approx(1 - (1 - inst) * (1 - stroke), rel=1e-12)
        if correlated:
            # the same touchdowns fail both: the union is the single mode, exactly
            assert inst == stroke == joint
            assert product > joint + 0.9 * inst * inst        # overstated by ~ P^2
        else:
            p = P[s]
            tol = 4 * _se(2 * p - p * p, rec["ess"])
            assert joint == pytest.approx(product, abs=tol) and joint == pytest.approx(2 * p - p * p, abs=tol)
        # the joint record carries the same kind of bound as a mode
        assert rec["joint"]["upper_bound"] > joint and rec["joint"]["modes"][:2] == ["instability", "primary_stroke"]


def test_fitted_joint_curve_and_composite_map(group):
    correlated, _, model = group
    joint = model["joint"]
    assert joint["kind"] == "trend" and joint["fit"] == "mle"
    for s, est, product in joint["check_joint_vs_product"]:
        assert est < product if correlated else est == pytest.approx(product, rel=0.2), s
    # the composite of a pixel at each tested slope (sigma_S 0: S_ub = S)
    n = len(SLOPES)
    terrain = TerrainLayers(np.array([SLOPES], float), np.zeros((1, n)), np.zeros((1, n)), np.zeros((1, n)),
                            np.full((1, n), 30.0))
    modes = dict(model["modes"])
    modes["ground_contact"] = {"kind": "none", "reason": "not in this toy"}
    maps = failure_maps(modes, terrain)
    joint_map = joint_composite(failure_map("any", joint, terrain), None)
    product_map = composite_map(maps, ["instability", "primary_stroke"])
    if correlated:
        # the joint curve follows the single mode; the product stacks the two
        assert np.all(product_map > joint_map)
        np.testing.assert_allclose(joint_map, maps["instability"], rtol=0.25)
    else:
        np.testing.assert_allclose(joint_map, product_map, rtol=0.2)
