"""Thesis worked numbers of 8.2.1-8.2.3 and properties of eq. 8.1-8.7."""

import numpy as np
import pytest
from scipy import stats

from landsafe.assessment.contact import contact_probability, residual_clearance
from landsafe.assessment.instability import (
    instability_probability,
    slope_confidence_bounds,
    weibull_instability_probability,
)
from landsafe.assessment.stroke import (THESIS_BOUND_OF_MODE, conservative_slope_bound, stroke_exceedance_probability,
                                       stroke_probability_map)

# Table 8-4 (lognormal, 95 % confidence data), Table 8-5 (trends), Table 8-6 (soil case)
MU_L, SIGMA = 3.3158, 0.2081
TREND = {"primary_stroke": (5.4e-5, 0.2369), "secondary_compression": (1.5e-3, 0.1618),
         "secondary_tension": (7.4e-3, -0.1414)}
MU_GC, SIGMA_GC = 0.523, 0.0134


def test_8_2_1_upper_slope_bound():
    lower, upper = slope_confidence_bounds(11.3, 1.2, 20, 0.95)
    assert upper == pytest.approx(11.76, abs=0.005)
    assert 11.3 - lower == pytest.approx(upper - 11.3)


def test_8_2_1_instability_example():
    p = instability_probability(11.3, 1.2, 20, MU_L, SIGMA, 0.95)
    assert p == pytest.approx(2.1e-5, rel=0.05)  # we get 2.17e-5


def test_8_2_2_stroke_example():
    a, b = TREND["secondary_compression"]
    p = stroke_probability_map("secondary_compression", 11.3, 1.2, 20, a, b, 0.95)
    assert p == pytest.approx(0.010, abs=0.0005)


def test_8_2_2_tension_uses_lower_bound():
    a, b = TREND["secondary_tension"]
    lower, _ = slope_confidence_bounds(11.3, 1.2, 20, 0.95)
    p = stroke_probability_map("secondary_tension", 11.3, 1.2, 20, a, b, 0.95)
    assert p == pytest.approx(a * np.exp(b * lower))
    assert p > stroke_exceedance_probability(11.3, a, b)  # b < 0: the bound is the adverse side


@pytest.mark.parametrize("mode", ["primary_stroke", "secondary_compression", "secondary_tension"])
def test_every_stroke_trend_is_taken_at_its_adverse_slope_bound(mode):
    """The end of eq. 8.2's interval follows the trend's sign, not the mode: a tension trend that
    grows with slope (our RLL's) is read at S_ub, a compression trend that falls at S_lb; with the
    thesis's Table 8-5 signs this is the thesis's choice (test above)."""
    lower, upper = slope_confidence_bounds(11.3, 1.2, 20, 0.95)
    rising = stroke_probability_map(mode, 11.3, 1.2, 20, 0.03, 0.06, 0.95)
    falling = stroke_probability_map(mode, 11.3, 1.2, 20, 0.03, -0.06, 0.95)
    assert rising == pytest.approx(0.03 * np.exp(0.06 * upper))
    assert falling == pytest.approx(0.03 * np.exp(-0.06 * lower))
    nominal_rising = stroke_exceedance_probability(11.3, 0.03, 0.06)
    nominal_falling = stroke_exceedance_probability(11.3, 0.03, -0.06)
    assert rising > nominal_rising and falling > nominal_falling


def test_thesis_bound_of_each_mode_is_the_conservative_end_for_table_8_5():
    for mode, bound in THESIS_BOUND_OF_MODE.items():
        assert conservative_slope_bound(TREND[mode][1]) == bound


def test_8_2_3_contact_example():
    mu, sd = residual_clearance(0.45, 0.05, MU_GC, SIGMA_GC)
    assert mu == pytest.approx(0.073)
    assert sd == pytest.approx(0.0517, abs=1e-4)
    # thesis: 0.078; Phi(-0.073 / 0.05176) = 0.0792 (the thesis rounds the z-score)
    assert contact_probability(0.45, 0.05, MU_GC, SIGMA_GC) == pytest.approx(0.078, abs=0.0015)


def test_instability_monotone_in_slope_and_sigma():
    s = np.linspace(0.0, 40.0, 401)
    p = instability_probability(s, 1.0, 9, MU_L, SIGMA)
    assert np.all(np.diff(p) >= 0) and p[0] < 1e-60 and p[-1] > 0.5
    assert instability_probability(0.0, 0.0, 9, MU_L, SIGMA) == 0.0
    sig = np.linspace(0.0, 5.0, 51)
    assert np.all(np.diff(instability_probability(11.3, sig, 9, MU_L, SIGMA)) > 0)


def test_instability_at_median_is_half_for_zero_sigma():
    assert instability_probability(np.exp(MU_L), 0.0, 9, MU_L, SIGMA) == pytest.approx(0.5)


def test_weibull_variant():
    p = weibull_instability_probability(20.0, 0.0, 9, k=4.0, lam=25.0)
    assert p == pytest.approx(1 - np.exp(-(20 / 25) ** 4))
    s = np.linspace(0, 40, 81)
    assert np.all(np.diff(weibull_instability_probability(s, 1.0, 9, 4.0, 25.0)) >= 0)


def test_too_few_inliers_is_unassessed():
    assert np.isnan(instability_probability(10.0, 1.0, 1, MU_L, SIGMA))
    assert np.isnan(instability_probability(np.nan, 1.0, 9, MU_L, SIGMA))


def test_t_quantile_is_one_sided_confidence():
    lower, upper = slope_confidence_bounds(10.0, 2.0, 9, 0.90)
    assert upper - 10.0 == pytest.approx(2.0 / 3.0 * stats.t.ppf(0.90, 8))


def test_lower_bound_clipped_at_zero():
    lower, _ = slope_confidence_bounds(0.1, 3.0, 9)
    assert lower == 0.0


def test_stroke_trend_clipped_to_one_and_monotone():
    a, b = TREND["primary_stroke"]
    assert stroke_exceedance_probability(200.0, a, b) == 1.0
    s = np.linspace(0, 35, 36)
    assert np.all(np.diff(stroke_probability_map("primary_stroke", s, 1.0, 9, a, b)) > 0)
    assert np.all(np.diff(stroke_probability_map("secondary_tension", s + 5, 1.0, 9,
                                                  *TREND["secondary_tension"])) < 0)


def test_contact_monotone_in_roughness_and_limits():
    r = np.linspace(-0.5, 1.0, 151)
    p = contact_probability(r, 0.05, MU_GC, SIGMA_GC)
    assert np.all(np.diff(p) >= 0) and p[-1] > 0.99 and p[0] < 1e-12
    assert contact_probability(MU_GC, 0.05, MU_GC, SIGMA_GC) == pytest.approx(0.5)
    assert contact_probability(0.6, 0.0, 0.5, 0.0) == 1.0
    assert contact_probability(0.4, 0.0, 0.5, 0.0) == 0.0


def test_contact_matches_monte_carlo():
    rng = np.random.default_rng(1)
    x = rng.normal(MU_GC, SIGMA_GC, 400_000) - rng.normal(0.45, 0.05, 400_000)
    p_mc = np.mean(x <= 0)
    se = np.sqrt(p_mc * (1 - p_mc) / x.size)
    assert abs(contact_probability(0.45, 0.05, MU_GC, SIGMA_GC) - p_mc) < 4 * se


def test_bad_inputs_raise():
    with pytest.raises(ValueError, match="confidence"):
        slope_confidence_bounds(1.0, 1.0, 9, 1.5)
    with pytest.raises(ValueError, match="sigma"):
        instability_probability(1.0, 1.0, 9, MU_L, 0.0)
    with pytest.raises(ValueError, match="unknown stroke mode"):
        stroke_probability_map("tertiary", 1.0, 1.0, 9, 1.0, 1.0)
    with pytest.raises(ValueError, match="roughness_sigma_m"):
        contact_probability(0.1, -0.1, MU_GC, SIGMA_GC)
