"""MLE path: a mode no touchdown exceeded gets the per-case bound model (estimate 0, bound the
per-case zero-failure bounds), never a curve fitted to floors (issue 22 item 3)."""

import numpy as np
import pytest
from test_case_statistics import LIMITS, synthetic_case

from landsafe.assessment.failure_maps import validate_mode_model
from landsafe.stats.case_statistics import case_statistics
from landsafe.stats.failure_models import build_failure_model, campaign_touchdowns

#: the toy never strokes 10 m nor reaches d_stab <= -10 m: both modes see 0 exceedances
NEVER = {**LIMITS, "instability": -10.0, "primary_stroke": 10.0}
SETTINGS = {"failed_runs": "exclude", "curve_bootstrap_samples": 40}
GROUP = {"name": "TOY-F-R-L", "lander": "TOY", "feature": "F", "soil": "R", "gravity": "L", "slopes_deg": [5, 10, 20]}


@pytest.fixture(scope="module")
def model():
    data = [synthetic_case(s, n=300) for s in GROUP["slopes_deg"]]
    records = [case_statistics(ds, NEVER, settings=SETTINGS) for ds in data]
    touchdowns = [campaign_touchdowns(ds, rec, settings=SETTINGS) for ds, rec in zip(data, records)]
    return records, build_failure_model(GROUP, records, records[0], SETTINGS, touchdowns, touchdowns[0])


def test_never_exceeded_modes_are_the_per_case_bound_model(model):
    records, model = model
    for mode in ("primary_stroke", "instability"):
        m = model["modes"][mode]
        assert (m["kind"], m["fit"], m["bound_only"], m["n_exceedances"]) == ("case_bounds", "case_bounds", True, 0)
        bounds = [r["modes"][mode]["upper_bound"] for r in records]
        assert m["estimate"] == {"kind": "table", "slope_deg": [5.0, 10.0, 20.0], "p": [0.0, 0.0, 0.0],
                                 "slope_unit": "deg"}
        assert m["upper"]["p"] == pytest.approx(bounds, rel=1e-12) and m["upper"]["slope_deg"] == [5.0, 10.0, 20.0]
        assert "fit_rejected" not in m
        validate_mode_model(mode, m)
    # a mode with exceedances gets a curve (or a labelled refusal), never the silent bound model
    comp = model["modes"]["secondary_compression"]
    assert comp["n_exceedances"] > 0 and (comp["fit"] == "mle" or comp["fit_rejected"])
