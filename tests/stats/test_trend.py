"""Exponential trend of eq. 6.21 / 8.3."""

import numpy as np
import pytest

from landsafe.stats.probability_curve import FitError
from landsafe.stats.trend import fit_trend


def test_recovers_table_8_5_compression_trend_and_8_2_2_example():
    slope = np.array([15.0, 20, 25, 30, 35])
    t = fit_trend(slope, 1.5e-3 * np.exp(0.1618 * slope))
    assert t.a == pytest.approx(1.5e-3) and t.b == pytest.approx(0.1618) and t.r == pytest.approx(1.0)
    assert float(t(11.76)) == pytest.approx(0.010, abs=0.0005)  # 8.2.2 worked example


def test_decreasing_trend_zero_points_and_errors():
    slope = np.array([0.0, 5, 10, 15, 20])
    p = 7.4e-3 * np.exp(-0.1414 * slope)
    p[-1] = 0.0  # no exceedance observed at 20 deg
    t = fit_trend(slope, p)
    assert t.b == pytest.approx(-0.1414) and t.r == pytest.approx(-1.0)
    assert t.excluded == [{"theta": 20.0, "p": 0.0, "reason": "P = 0"}]
    with pytest.raises(FitError):
        fit_trend([5.0, 10.0], [0.0, 1e-3])


def test_trend_edges_flat_points_one_and_a_single_theta():
    """P = 1 is a usable trend point (eq. 6.21 is fitted to log P, log 1 = 0); equal P give r = 0
    (no trend to correlate); one theta for all points is no trend either; shapes must agree."""
    t = fit_trend([10.0, 20.0], [0.5, 1.0])
    assert t.b == pytest.approx(np.log(2) / 10) and t.r == pytest.approx(1.0) and t.excluded == []
    with pytest.raises(FitError, match=r"trend fit needs >= 2 points with P > 0 \(got 1\)"):
        fit_trend([10.0, 20.0], [0.0, 0.5])
    flat = fit_trend([10.0, 20.0, 30.0], [0.2, 0.2, 0.2])
    assert flat.a == pytest.approx(0.2) and flat.b == pytest.approx(0.0, abs=1e-15) and flat.r == 0.0
    with pytest.raises(FitError, match="same theta"):
        fit_trend([1.0, 1.0, 1.0], [0.1, 0.2, 0.3])
    with pytest.raises(FitError, match="1-D of one length"):
        fit_trend([1.0, 2.0, 3.0], [0.1, 0.2])
    # a NaN P with a finite theta (and the reverse) is left out, as is a negative theta only where
    # the curve needs theta > 0: small positive slopes (0 < theta <= 1 deg) stay
    t = fit_trend([0.5, 1.0, 2.0, np.nan, 4.0], [0.01, 0.02, np.nan, 0.1, 0.2])
    assert [e["reason"] for e in t.excluded] == ["not finite", "not finite"] and t.used.tolist() == [1, 1, 0, 0, 1]
