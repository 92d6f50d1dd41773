"""The dictionaries the fitted curves write into failure_models/{group}.json."""

from __future__ import annotations

import numpy as np
import pytest

from landsafe.stats.probability_curve import fit_probability_curve
from landsafe.stats.trend import fit_trend


def test_probability_curve_record():
    theta = np.array([5.0, 10.0, 20.0, 40.0])
    p = np.array([0.0, 0.1, 0.5, 0.9])
    c = fit_probability_curve(theta, p, "lognormal")
    d = c.to_dict()
    assert set(d) == {"family", "params", "gof", "points", "residuals", "excluded"}
    assert d["family"] == "lognormal" and d["params"] == c.params and d["gof"]["r"] == c.r
    assert d["points"] == [[10.0, 0.1], [20.0, 0.5], [40.0, 0.9]]
    assert [t for t, _ in d["residuals"]] == theta.tolist()
    assert d["residuals"][0][1] == pytest.approx(float(c(5.0)))           # F(theta) - 0 at the excluded point
    assert d["gof"]["max_abs_residual"] == pytest.approx(np.max(np.abs(c(theta[1:]) - p[1:])))
    assert d["excluded"] == [{"theta": 5.0, "p": 0.0, "reason": "P = 0"}]
    np.testing.assert_allclose(c([10.0, 20.0]), c.frozen().cdf([10.0, 20.0]))


def test_trend_record():
    t = fit_trend([0.0, 10.0, 20.0], [0.0, 0.02, 0.08])
    d = t.to_dict()
    assert set(d) == {"a", "b", "gof", "points", "residuals", "excluded"}
    assert d["b"] == pytest.approx(np.log(4.0) / 10.0) and d["a"] == pytest.approx(0.02 / 4.0)
    assert d["points"] == [[10.0, 0.02], [20.0, 0.08]] and d["excluded"][0]["reason"] == "P = 0"
    assert d["residuals"][0] == [0.0, pytest.approx(0.005)]
