"""The safety.csv column table and the Weibull instability family's argument checks."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from landsafe.assessment import run
from landsafe.assessment.failure_maps import MODES
from landsafe.assessment.instability import weibull_instability, weibull_instability_probability
from landsafe.assessment.safety import CellAggregate, landing_safety, safety_table


def test_safety_columns_describe_every_column_of_the_table():
    columns = run._safety_columns()
    assert columns == run.SAFETY_COLUMNS
    res = landing_safety(np.array([[0.5, 0.5]]), CellAggregate(np.array([[0.1, 0.0]]), np.ones((1, 2))))
    rows = safety_table({**{m: {"p0": res, "p1": res} for m in MODES},
                         **{f"{m}_upper": {"p0": res, "p1": res} for m in MODES}}, {})
    assert list(columns) == list(rows[0]) and len(rows) == len(MODES)
    for disp, what in (("p0", "without HDA (P0)"), ("p1", "with HDA (P1)")):
        for key in ("p_safe", "p_fail", "p_nodata", "p_outside", "p_safe_if_unassessed_safe", "p_fail_upper",
                    "p_safe_lower"):
            assert what in columns[f"{key}_{disp}"], key
    # one kind of number per column: the estimate columns say so, the bound columns are 95 % bounds
    assert "estimate" in columns["p_fail_p0"] and "95 % upper bound" in columns["p_fail_upper_p0"]
    assert "95 % lower bound" in columns["p_safe_lower_p1"]
    # a mode without a bound map has NaN bounds, never its estimate in the bound column
    bare = safety_table({"instability": {"p0": res, "p1": res}}, {})[0]
    assert np.isnan(bare["p_fail_upper_p0"]) and np.isnan(bare["p_safe_lower_p1"])
    assert "eq. 1.3" in columns["p_safe_p0"] and "orientation only" in columns["thesis_p_safe_p1"]
    assert "without HDA" in columns["thesis_p_safe_p0"] and "with HDA" in columns["thesis_p_safe_p1"]


def test_weibull_family_checks_its_parameters():
    s = np.array([0.0, 5.0, 12.0])
    np.testing.assert_allclose(weibull_instability(s, 0.5, 0.5), stats.weibull_min.cdf(s, 0.5, scale=0.5))
    np.testing.assert_allclose(weibull_instability([5, 12], 2, 10), 1 - np.exp(-(np.array([5.0, 12.0]) / 10) ** 2))
    for k, lam in ((0.0, 10.0), (2.0, 0.0), (-1.0, 10.0), (2.0, -1.0)):
        with pytest.raises(ValueError, match="Weibull k and lambda must be > 0"):
            weibull_instability(s, k, lam)
    p = weibull_instability_probability(np.array([10.0, np.nan]), np.array([1.0, 1.0]), np.array([20, 20]), 3.0, 15.0)
    s_ub = 10.0 + 1.0 / np.sqrt(20) * stats.t.ppf(0.95, 19)
    assert p[0] == pytest.approx(1 - np.exp(-(s_ub / 15.0) ** 3)) and np.isnan(p[1])


def test_weibull_instability_uses_the_confidence_it_is_given():
    """Eq. 8.2 at 99 %: S_ub = S + sigma_S / sqrt(eta) t_0.99(eta - 1), further up than at 95 %."""
    p = weibull_instability_probability(10.0, 1.0, 20, 3.0, 15.0, confidence=0.99)
    s_ub = 10.0 + 1.0 / np.sqrt(20) * stats.t.ppf(0.99, 19)
    assert float(p) == pytest.approx(1 - np.exp(-(s_ub / 15.0) ** 3), rel=1e-12)
    assert float(p) > float(weibull_instability_probability(10.0, 1.0, 20, 3.0, 15.0))


def test_failure_maps_need_every_mode_and_pass_the_confidence():
    from landsafe.assessment.failure_maps import TerrainLayers, failure_map, failure_maps

    terrain = TerrainLayers(*(np.array([[12.0]]), np.array([[1.5]]), np.array([[0.1]]), np.array([[0.02]]),
                              np.array([[10.0]])))
    models = {"instability": {"kind": "cdf", "family": "lognormal", "params": {"mu": 3.0, "sigma": 0.5}},
              "ground_contact": {"kind": "clearance_normal", "mean": 0.5, "std": 0.1},
              "primary_stroke": {"kind": "trend", "a": 0.01, "b": 0.1},
              "secondary_compression": {"kind": "trend", "a": 0.01, "b": 0.1},
              "secondary_tension": {"kind": "trend", "a": 0.05, "b": -0.1}}
    maps = failure_maps(models, terrain, confidence=0.8)
    for mode in MODES:
        assert maps[mode][0, 0] == failure_map(mode, models[mode], terrain, 0.8)[0, 0]
    assert maps["instability"][0, 0] < failure_map("instability", models["instability"], terrain)[0, 0]
    partial = {m: v for m, v in models.items() if m != "secondary_tension"}
    with pytest.raises(ValueError, match=r"missing for modes \['secondary_tension'\]"):
        failure_maps(partial, terrain)


def test_safety_rows_label_and_optimistic_column():
    res = landing_safety(np.array([[0.5, 0.3]]), CellAggregate(np.array([[0.1, np.nan]]), np.array([[1.0, 0.0]])))
    rows = safety_table({"instability": {"p0": res}, "tipping": {"p0": res}}, {"instability": "Instability"})
    assert rows[0]["label"] == "Instability" and rows[1]["label"] == "tipping"     # unknown mode: its name
    assert rows[0]["p_fail_p0"] == pytest.approx(0.05) and rows[0]["p_nodata_p0"] == pytest.approx(0.3)
    assert rows[0]["p_safe_if_unassessed_safe_p0"] == pytest.approx(0.95)          # 1 - p_fail
    assert rows[0]["p_safe_p0"] == pytest.approx(0.45) and rows[0]["p_outside_p0"] == pytest.approx(0.2)
    assert np.isnan(rows[1]["thesis_p_safe_p0"])                                    # no Table 8-8 row
