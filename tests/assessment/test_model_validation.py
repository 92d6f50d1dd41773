"""validate_mode_model: every refusal names where, the mode and the key; the limits of each
parameter (zero allowed where the equation allows it)."""

from __future__ import annotations

import pytest

from landsafe.assessment.failure_maps import validate_mode_model

LOGN = {"kind": "cdf", "family": "lognormal", "params": {"mu": 3.0, "sigma": 0.3}}
WEIB = {"kind": "cdf", "family": "weibull", "params": {"k": 2.0, "lambda": 20.0}}
TREND = {"kind": "trend", "a": 1e-3, "b": 0.1}
GC = {"kind": "clearance_normal", "mean": 0.5, "std": 0.1}


@pytest.mark.parametrize("mode, model, message", [
    ("tilt", LOGN, "failure model: mode 'tilt': unknown failure mode; known: ['instability', "),
    ("instability", {"kind": "clearance_normal"}, "failure model: mode 'instability': kind 'clearance_normal' cannot "
     "be mapped; expected one of ['case_bounds', 'cdf', 'none', 'trend']"),
    ("instability", {**LOGN, "params": {"sigma": 0.3}}, "failure model: mode 'instability' params: missing key 'mu'"),
    ("instability", {"kind": "cdf", "family": "lognormal"}, "mode 'instability' params: missing key 'mu'"),
    ("primary_stroke", {"kind": "trend", "b": 0.1}, "failure model: mode 'primary_stroke': missing key 'a'"),
    ("ground_contact", {"kind": "clearance_normal", "mean": 0.5}, "failure model: mode 'ground_contact': missing key 'std'"),
    ("instability", {**LOGN, "params": {"mu": 3.0, "sigma": 0.0}}, "mode 'instability': lognormal sigma must be > 0"),
    ("instability", {**LOGN, "params": {"mu": 3.0}}, "mode 'instability' params: missing key 'sigma'"),
    ("instability", {**WEIB, "params": {"k": 0.0, "lambda": 20.0}}, "mode 'instability': Weibull k and lambda must be > 0"),
    ("instability", {**WEIB, "params": {"k": 2.0, "lambda": 0.0}}, "mode 'instability': Weibull k and lambda must be > 0"),
    ("instability", {**WEIB, "params": {"lambda": 20.0}}, "mode 'instability' params: missing key 'k'"),
    ("instability", {**WEIB, "params": {"k": 2.0}}, "mode 'instability' params: missing key 'lambda'"),
    ("instability", {**WEIB, "params": {"k": float("nan"), "lambda": 2.0}}, "params: k = nan is not finite"),
    ("instability", {**LOGN, "slope_unit": "rad"}, "mode 'instability': slope_unit 'rad'; the fits are in deg"),
    ("primary_stroke", {**TREND, "a": -1e-3}, "mode 'primary_stroke': trend a must be >= 0"),
    ("primary_stroke", {"kind": "trend", "a": 1e-3}, "failure model: mode 'primary_stroke': missing key 'b'"),
    ("primary_stroke", {**TREND, "slope_unit": "rad"}, "mode 'primary_stroke': slope_unit 'rad'; the fits are in deg"),
    ("ground_contact", {**GC, "std": -0.1}, "mode 'ground_contact': std must be >= 0"),
    ("ground_contact", {"kind": "clearance_normal", "std": 0.1}, "mode 'ground_contact': missing key 'mean'"),
    ("ground_contact", {**GC, "units": "mm"}, "mode 'ground_contact': units 'mm'; expected 'm'"),
])
def test_refusals_name_the_mode_and_the_key(mode, model, message):
    with pytest.raises(ValueError) as err:
        validate_mode_model(mode, model)
    assert message in str(err.value)
    with pytest.raises(ValueError, match=r"^results/f\.json: mode"):
        validate_mode_model(mode, model, where="results/f.json")


@pytest.mark.parametrize("mode, model", [
    ("instability", LOGN), ("instability", WEIB), ("instability", TREND), ("instability", {"kind": "none"}),
    ("instability", {**LOGN, "params": {"mu": 3.0, "sigma": 1e-9}}),
    ("instability", {**WEIB, "params": {"k": 0.5, "lambda": 0.5}}),              # shape and scale below 1
    ("primary_stroke", {**TREND, "a": 0.0}), ("ground_contact", {**GC, "std": 0.0}),
])
def test_models_at_their_limits_are_accepted(mode, model):
    validate_mode_model(mode, model)
