"""Table 6-3 in -> Tables 6-4, 6-5 and 6-6 out (thesis 6.3.2)."""

import numpy as np
import pytest

from landsafe.stats.probability_curve import FitError, fit_probability_curve

SLOPE = np.array([5, 10, 15, 20, 25.0])
P_NOM = np.array([0.0001, 0.0023, 0.3635, 0.7533, 0.9593])  # Table 6-3
P_95 = np.array([0.0008, 0.0068, 0.4090, 0.7941, 0.9780])
# Reading (docs/statistics.md): Table 6-3 rounds P(5 deg) to 0.0001; the thesis fitted the
# unrounded value, which the nominal rows of Tables 6-4/6-5 pin to about 5.5e-5.
P_NOM_UNROUNDED = P_NOM.copy()
P_NOM_UNROUNDED[0] = 5.5e-5


def test_table_6_5_lognormal_95():
    c = fit_probability_curve(SLOPE, P_95, "lognormal")
    assert c.params["mu_L"] == pytest.approx(2.75, abs=0.005)
    assert c.params["sigma"] == pytest.approx(0.30, abs=0.005)
    assert c.params["median"] == pytest.approx(15.66, abs=0.02)
    assert c.r == pytest.approx(0.9583, abs=0.001)
    # Table 6-6, LogNormal 95 % column
    assert c.residuals == pytest.approx([-0.0007, 0.0629, 0.0344, -0.0044, -0.0397], abs=0.001)


def test_table_6_5_lognormal_nominal():
    c = fit_probability_curve(SLOPE, P_NOM_UNROUNDED, "lognormal")
    assert c.params["mu_L"] == pytest.approx(2.82, abs=0.005)
    assert c.params["sigma"] == pytest.approx(0.27, abs=0.01)
    assert c.params["median"] == pytest.approx(16.83, abs=0.02)
    assert c.r == pytest.approx(0.9707, abs=0.001)
    # Table 6-6 nominal; its +0.0247 at 15 deg carries a sign slip (F(15) = 0.339 < 0.3635)
    assert c.residuals[[0, 1, 3, 4]] == pytest.approx([0.0, 0.0278, -0.0200, -0.0358], abs=0.002)
    assert abs(c.residuals[2]) == pytest.approx(0.0247, abs=0.002)
    # with the rounded 0.0001 the fit moves by less than the table's last digit in mu_L
    assert fit_probability_curve(SLOPE, P_NOM, "lognormal").params["mu_L"] == pytest.approx(2.82, abs=0.005)


def test_table_6_4_weibull():
    c95 = fit_probability_curve(SLOPE, P_95, "weibull")
    assert c95.params["tau"] == pytest.approx(5.68, abs=0.05)
    assert np.log(c95.params["lambda"]) == pytest.approx(np.log(5.1e-8), abs=0.15)
    assert c95.r == pytest.approx(0.9767, abs=0.001)
    assert c95.residuals == pytest.approx([-0.0003, 0.0175, -0.1910, -0.0775, 0.0107], abs=0.002)
    cn = fit_probability_curve(SLOPE, P_NOM_UNROUNDED, "weibull")
    assert cn.params["tau"] == pytest.approx(7.29, abs=0.05)
    assert np.log(cn.params["lambda"]) == pytest.approx(np.log(3.49e-10), abs=0.15)
    assert cn.r == pytest.approx(0.9822, abs=0.001)
    assert cn.residuals == pytest.approx([0.0, 0.0047, -0.2378, -0.0875, 0.0370], abs=0.003)
    # 6.3.2: the lognormal is the better model (smaller residuals)
    assert np.abs(fit_probability_curve(SLOPE, P_95, "lognormal").residuals).max() < np.abs(c95.residuals).max()


def test_exact_recovery_and_scipy_consistency():
    from scipy import stats
    theta = np.array([5.0, 10, 15, 20, 30])
    p = stats.lognorm(s=0.3, scale=np.exp(2.9)).cdf(theta)
    c = fit_probability_curve(theta, p, "lognormal")
    assert c.params["mu_L"] == pytest.approx(2.9, rel=1e-9) and c.r == pytest.approx(1.0)
    w = stats.weibull_min(c=4.0, scale=18.0).cdf(theta)
    cw = fit_probability_curve(theta, w, "weibull")
    assert cw.params["tau"] == pytest.approx(4.0) and cw.params["scale"] == pytest.approx(18.0)
    assert cw(theta) == pytest.approx(w)


def test_zero_and_one_points_are_excluded_not_fatal():
    theta = np.array([0.0, 5, 10, 15, 20, 25, 30])
    p = np.array([0.0, 0.0, 0.0023, 0.3635, 0.7533, 0.9593, 1.0])
    c = fit_probability_curve(theta, p, "lognormal")
    assert c.used.sum() == 4
    assert {e["reason"] for e in c.excluded} == {"P = 0", "P = 1"}
    assert len(c.residuals) == 7
    with pytest.raises(FitError, match="needs >= 3"):
        fit_probability_curve([5, 10, 15], [0.0, 0.0, 0.5], "lognormal")
    with pytest.raises(FitError, match="does not increase"):
        fit_probability_curve([5, 10, 15], [0.5, 0.3, 0.1], "weibull")
    with pytest.raises(FitError, match="outside"):
        fit_probability_curve([5, 10, 15], [0.5, 1.3, 0.1], "weibull")


def _lognormal_points(theta, mu, sigma):
    from scipy import stats

    return stats.norm.cdf((np.log(theta) - mu) / sigma)


def test_default_family_is_lognormal_and_wide_curves_fit():
    """sigma = 1.5: a QQ slope 1/sigma below 1 is still an increasing curve."""
    theta = np.array([2.0, 5.0, 10.0, 30.0])
    c = fit_probability_curve(theta, _lognormal_points(theta, np.log(8.0), 1.5))
    assert c.family == "lognormal"
    assert c.params == pytest.approx({"mu_L": np.log(8.0), "sigma": 1.5, "median": 8.0}, rel=1e-9)


def test_points_without_a_qq_coordinate_are_left_out_with_their_reason():
    theta = np.array([0.0, 4.0, 8.0, 16.0])
    p = np.r_[0.01, _lognormal_points(theta[1:], np.log(8.0), 0.5)]   # theta = 0: no ln(theta), off the curve
    c = fit_probability_curve(theta, p, min_points=2)
    assert c.excluded == [{"theta": 0.0, "p": pytest.approx(p[0]), "reason": "theta <= 0"}]
    assert c.params == pytest.approx({"mu_L": np.log(8.0), "sigma": 0.5, "median": 8.0}, rel=1e-9)
    two = fit_probability_curve(theta[1:3], p[1:3], min_points=2)       # two points are enough when asked
    assert two.params["sigma"] == pytest.approx(0.5, rel=1e-9)
    with pytest.raises(FitError, match=r"lognormal fit needs >= 3 points with 0 < P < 1 and theta > 0 \(got 2\)"):
        fit_probability_curve(theta[1:3], p[1:3])


def test_unfittable_points_say_why():
    with pytest.raises(FitError, match="all usable points have the same theta"):
        fit_probability_curve([10.0, 10.0, 10.0], [0.1, 0.2, 0.3])
    with pytest.raises(FitError, match=r"lognormal fit: P_fail does not increase with theta \(QQ slope 0\)"):
        fit_probability_curve([5.0, 10.0, 20.0], [0.2, 0.2, 0.2])
    with pytest.raises(ValueError, match=r"family must be one of \('lognormal', 'weibull'\), got 'gamma'"):
        fit_probability_curve([5.0, 10.0, 20.0], [0.1, 0.2, 0.3], "gamma")


def test_slopes_below_one_degree_are_curve_points():
    """The lognormal / Weibull QQ coordinate needs theta > 0, not theta > 1: 0.5 and 1 deg stay."""
    theta = np.array([0.5, 1.0, 2.0])
    c = fit_probability_curve(theta, _lognormal_points(theta, np.log(1.5), 0.8))
    assert c.excluded == [] and c.params["median"] == pytest.approx(1.5, rel=1e-9)
