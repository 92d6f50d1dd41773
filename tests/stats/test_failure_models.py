"""Failure models from case records whose points lie exactly on a known curve (6.3.2, 6.4, 8.2).

The records are written by hand (the fields ``case_statistics`` writes), with P_i on a lognormal
or Weibull CDF or an exponential trend, so the QQ regression must return the curve's own
parameters (to rounding), r = 1 and zero residuals, and the choice among families, bounds and
fallbacks is decided by which curve the points were put on.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from landsafe.stats.failure_models import TREND_MODES, clearance_case_of
from landsafe.stats.failure_models import build_failure_model as _build

SLOPES = (6, 10, 14, 18, 24)
GROUP = {"name": "TOY-F-R-L", "lander": "TOY", "slopes_deg": list(SLOPES)}


def build_failure_model(group, recs, clearance=None, settings=None):
    """The thesis's QQ path (``curve_fit: qq95``): these records have no touchdowns to fit."""
    return _build(group, recs, clearance, {"curve_fit": "qq95", **(settings or {})})


def lognormal(mu, sigma):
    return lambda s: float(stats.norm.cdf((math.log(s) - mu) / sigma))      # eq. 6.19


def weibull(k, lam):
    return lambda s: 1.0 - math.exp(-((s / lam) ** k))                      # eq. 6.20, scale form


def records(nominal, bound, mode="instability", exceeding=(3, 5, 8, 13, 21), n=(400, 300, 500, 350, 450),
            ess=(120.0, 90.0, 150.0, 80.0, 130.0)):
    """One record per slope, ``mode`` holding P = nominal(S) and its bound bound(S)."""
    return [{"case": f"TOY-S{s:02d}-F-R-L",
             "modes": {mode: {"status": "ok", "estimate": nominal(s), "upper_bound": bound(s),
                              "unweighted_estimate": 0.5, "n_exceeding": k, "n": m, "ess": e}}}
            for s, k, m, e in zip(SLOPES, exceeding, n, ess)]


def test_exceedance_count_is_the_recorded_one_else_the_unweighted_fraction_of_n():
    recs = records(lognormal(3.0, 0.7), lognormal(2.7, 0.6))
    assert build_failure_model(GROUP, recs)["modes"]["instability"]["n_exceedances"] == 50
    for rec in recs:  # a record written before n_exceeding existed
        del rec["modes"]["instability"]["n_exceeding"]
    assert build_failure_model(GROUP, recs)["modes"]["instability"]["n_exceedances"] == (400 + 300 + 500 + 350 + 450) / 2


def points(curve):
    return pytest.approx(np.array([[float(s), curve(s)] for s in SLOPES]), rel=1e-12)


def test_lognormal_instability_returns_the_curve_of_the_bound_points():
    nominal, bound = lognormal(math.log(20.0), 0.7), lognormal(math.log(15.0), 0.6)
    inst = build_failure_model(GROUP, records(nominal, bound))["modes"]["instability"]
    assert (inst["kind"], inst["family"], inst["bound"], inst["slope_unit"]) == ("cdf", "lognormal", "upper95", "deg")
    assert inst["params"] == pytest.approx({"mu": math.log(15.0), "sigma": 0.6, "median": 15.0}, rel=1e-9)
    assert np.array(inst["points"]) == points(bound)
    assert inst["gof"]["r"] == pytest.approx(1.0, abs=1e-12)
    assert [s for s, _ in inst["residuals"]] == list(SLOPES)
    assert np.abs([d for _, d in inst["residuals"]]).max() < 1e-12 and inst["excluded"] == []
    # the counts: exceedances summed, the smallest N and ESS of the cases; exceedances seen
    assert (inst["n_exceedances"], inst["n"], inst["ess"], inst["bound_only"]) == (50, 300, 80.0, False)
    # the other point set, fitted with the same family (Tables 6-4 / 6-5 give both)
    alt = inst["alternative"]
    assert (alt["kind"], alt["family"], alt["bound"]) == ("cdf", "lognormal", "nominal")
    assert alt["params"] == pytest.approx({"mu": math.log(20.0), "sigma": 0.7, "median": 20.0}, rel=1e-9)
    assert np.array(alt["points"]) == points(nominal)


def test_weibull_parameters_are_shape_scale_and_the_thesis_lambda():
    bound, nominal = weibull(3.0, 30.0), weibull(2.5, 40.0)
    inst = build_failure_model(GROUP, records(nominal, bound), settings={"instability_family": "weibull"})
    inst = inst["modes"]["instability"]
    assert (inst["kind"], inst["family"]) == ("cdf", "weibull")
    # F = 1 - exp(-(S/lambda)^k) = 1 - exp(-lambda_6.20 S^k): lambda_6.20 = lambda^-k
    assert inst["params"] == pytest.approx({"k": 3.0, "lambda": 30.0, "lambda_eq_6_20": 30.0 ** -3}, rel=1e-9)
    assert inst["alternative"]["params"] == pytest.approx({"k": 2.5, "lambda": 40.0, "lambda_eq_6_20": 40.0 ** -2.5},
                                                          rel=1e-9)


@pytest.mark.parametrize("truth", ["lognormal", "weibull"])
def test_best_family_is_the_one_the_points_lie_on(truth):
    curve = lognormal(math.log(18.0), 0.5) if truth == "lognormal" else weibull(2.0, 25.0)
    inst = build_failure_model(GROUP, records(curve, curve), settings={"instability_family": "best"})
    inst = inst["modes"]["instability"]
    assert inst["family"] == truth
    assert inst["gof"]["r"] == pytest.approx(1.0, abs=1e-12)
    assert inst["alternative"]["family"] == truth


def test_nominal_bound_fits_the_estimates_and_compares_with_the_bounds():
    nominal, bound = lognormal(math.log(20.0), 0.7), lognormal(math.log(15.0), 0.6)
    inst = build_failure_model(GROUP, records(nominal, bound), settings={"failure_model_bound": "nominal"})
    inst = inst["modes"]["instability"]
    assert inst["bound"] == "nominal" and np.array(inst["points"]) == points(nominal)
    assert inst["params"]["median"] == pytest.approx(20.0, rel=1e-9)
    assert inst["alternative"]["bound"] == "upper95" and np.array(inst["alternative"]["points"]) == points(bound)


def test_unfittable_alternative_is_named_not_raised():
    nominal = lambda s: 0.0 if s < 18 else 0.01 * s                         # two usable points of five
    inst = build_failure_model(GROUP, records(nominal, lognormal(math.log(15.0), 0.6)))["modes"]["instability"]
    assert inst["kind"] == "cdf" and inst["bound"] == "upper95"
    alt = inst["alternative"]
    assert (alt["kind"], alt["bound"]) == ("none", "nominal")
    assert "needs >= 3 points" in alt["reason"] and "(got 2)" in alt["reason"]


def test_instability_that_no_cdf_fits_takes_the_trend_of_its_points():
    """P falling with slope: neither CDF fits (QQ slope < 0); the exponential trend does, exactly."""
    falling = lambda s: 0.4 * math.exp(-0.05 * s)
    inst = build_failure_model(GROUP, records(falling, falling), settings={"instability_family": "best"})
    inst = inst["modes"]["instability"]
    assert inst["kind"] == "trend" and inst["bound"] == "upper95"
    assert (inst["a"], inst["b"]) == (pytest.approx(0.4, rel=1e-9), pytest.approx(-0.05, rel=1e-9))
    assert np.array(inst["points"]) == points(falling)
    lognormal_error, weibull_error = inst["cdf_error"].split("; ")
    assert lognormal_error.startswith("lognormal: ") and "does not increase" in lognormal_error
    assert weibull_error.startswith("weibull: ") and "does not increase" in weibull_error
    assert (inst["n_exceedances"], inst["n"], inst["ess"], inst["bound_only"]) == (50, 300, 80.0, False)


def test_instability_without_any_point_is_none_with_the_points_it_had():
    """No exceedance and no usable point: the trend fails too, and the mode says why."""
    zero = lambda s: 0.0
    inst = build_failure_model(GROUP, records(zero, zero, exceeding=(0,) * 5))["modes"]["instability"]
    assert inst["kind"] == "none" and "trend fit needs" in inst["reason"]
    assert inst["points"] == [[float(s), 0.0] for s in SLOPES]
    assert "cdf_error" not in inst and inst["bound_only"] is True


@pytest.mark.parametrize("mode", TREND_MODES)
def test_trend_modes_return_the_exponential_of_their_points(mode):
    bound, nominal = (lambda s: 0.05 * math.exp(0.08 * s)), (lambda s: 0.02 * math.exp(0.1 * s))
    model = build_failure_model(GROUP, records(nominal, bound, mode=mode))["modes"]
    tr = model[mode]
    assert (tr["kind"], tr["bound"], tr["slope_unit"]) == ("trend", "upper95", "deg")
    assert (tr["a"], tr["b"]) == (pytest.approx(0.05, rel=1e-9), pytest.approx(0.08, rel=1e-9))
    assert np.array(tr["points"]) == points(bound) and tr["excluded"] == []
    # ln P is exactly linear in S: correlation 1, no residual
    assert tr["gof"] == {"r": pytest.approx(1.0, abs=1e-12), "max_abs_residual": pytest.approx(0.0, abs=1e-12)}
    assert (tr["n_exceedances"], tr["n"], tr["ess"]) == (50, 300, 80.0)
    for other in set(TREND_MODES) - {mode}:
        assert model[other]["kind"] == "none"


def test_clearance_case_is_the_named_one_else_the_flat_groups_lowest_slope():
    assert clearance_case_of({**GROUP, "slopes_deg": [20, 4, 12], "feature": "F", "soil": "R", "gravity": "L",
                              "clearance_case": None}) == "TOY-S04-F-R-L"
    assert clearance_case_of({**GROUP, "feature": "C40", "soil": "R", "gravity": "L",
                              "clearance_case": "TOY-S00-F-S-L"}) == "TOY-S00-F-S-L"
    assert clearance_case_of({**GROUP, "feature": "C40", "clearance_case": None}) is None
    assert clearance_case_of({**GROUP, "feature": "B10"}) is None


def test_ground_contact_model_names_its_case_or_why_it_has_none():
    flat = {"n_samples": 500, "ess": 140.0, "distributions": {"ground_clearance": {"candidates": {
        "normal": {"status": "ok", "r": 0.99, "params": {"mu": 0.45, "sigma": 0.2}}}}}}
    gc = build_failure_model({**GROUP, "feature": "C40"}, [], flat)["modes"]["ground_contact"]
    assert gc == {"kind": "clearance_normal", "mean": 0.45, "std": 0.2, "units": "m", "case": None,
                  "gof": {"r": 0.99}, "n": 500, "ess": 140.0}
    gc = build_failure_model(GROUP, [], flat)["modes"]["ground_contact"]
    assert gc["case"] == "TOY-S06-F-R-L"
    none = build_failure_model({**GROUP, "feature": "C40"}, [], None)["modes"]["ground_contact"]
    assert none["kind"] == "none" and "clearance_case" in none["reason"]
    bad = {"distributions": {"ground_clearance": {"candidates": {"normal": {"status": "degenerate",
                                                                            "reason": "needs >= 3 distinct values"}}}}}
    why = build_failure_model(GROUP, [], bad)["modes"]["ground_contact"]
    assert why == {"kind": "none", "reason": "normal clearance of TOY-S06-F-R-L: needs >= 3 distinct values"}
    empty = build_failure_model(GROUP, [], {})["modes"]["ground_contact"]
    assert empty["reason"] == "normal clearance of TOY-S06-F-R-L: no ground_clearance data"


def test_model_record_header_and_a_group_without_data():
    group = {"name": "TOY-C40-S-E", "lander": "TOY", "feature": "C40", "soil": "S", "gravity": "E", "slopes_deg": [6]}
    recs = [{"case": "TOY-S06-C40-S-E", "modes": {}}]
    flat = {"distributions": {"ground_clearance": {"candidates": {"normal": {"status": "bad_fit"}}}}}
    model = build_failure_model(group, recs, flat, settings={"confidence": 0.9})
    assert {k: v for k, v in model.items() if k != "modes"} == {
        "group": "TOY-C40-S-E", "lander": "TOY", "feature": "C40", "soil": "S", "gravity": "E",
        "cases": ["TOY-S06-C40-S-E"], "confidence": 0.9, "curve_fit": "qq95"}
    inst = model["modes"]["instability"]
    assert (inst["kind"], inst["n_exceedances"], inst["n"], inst["ess"]) == ("none", 0, 0, 0.0)
    assert model["modes"]["ground_contact"]["reason"] == "normal clearance of None: not identified"
    defaults = build_failure_model({"name": "TOY-F-R-L", "lander": "TOY", "slopes_deg": [6]}, recs)
    assert (defaults["feature"], defaults["soil"], defaults["gravity"], defaults["confidence"]) == ("F", "R", "L", 0.95)


def test_clearance_model_counts_default_to_zero():
    rec = {"distributions": {"ground_clearance": {"candidates": {"normal": {"status": "ok", "r": 0.9,
                                                                           "params": {"mu": 0.4, "sigma": 0.1}}}}}}
    gc = build_failure_model(GROUP, [], rec)["modes"]["ground_contact"]
    assert (gc["n"], gc["ess"]) == (0, 0.0)
