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
