"""Weighted maximum-likelihood P_fail(slope) curves over touchdowns (landsafe.stats.failure_curve).

Synthetic Bernoulli touchdowns with importance weights: a "condition" x is drawn from a proposal
q = U(0, 1) and weighted by p / q with p = Beta(2, 2) (density 6 x (1 - x)); a touchdown fails
when x < x_S, the p-quantile of the target law at P(S), so that the *weighted* failure rate is
P(S) exactly in expectation while the unweighted fraction is not. Seeds fixed: deterministic.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import optimize, special, stats

from landsafe.stats.failure_curve import (CaseFailures, CurveRejected, MAX_LOG_SIGMA, check_curve,
                                          fit_failure_curve)

SLOPES = (15.0, 20.0, 25.0, 30.0, 35.0)
TARGET = stats.beta(2, 2)


def lognormal(mu, sigma):
    return lambda s: stats.norm.cdf((np.log(s) - mu) / sigma)


def trend(a, b):
    return lambda s: a * np.exp(b * np.asarray(s, float))


def synthetic(p_of_s, n=3000, seed=0, weighted=True, slopes=SLOPES):
    """One case per slope: weights p/q and failures whose weighted rate is P(S) (module doc)."""
    rng = np.random.default_rng(seed)
    cases = []
    for s in slopes:
        if weighted:
            x = rng.random(n)
            w = TARGET.pdf(x)
            failed = x < TARGET.ppf(float(p_of_s(s)))
        else:
            w = np.ones(n)
            failed = rng.random(n) < float(p_of_s(s))
        cases.append(CaseFailures(s, w, failed, f"S{s:g}"))
    return cases


def test_weighted_rate_is_the_target_law_not_the_unweighted_fraction():
    cases = synthetic(lambda s: 0.2, n=20000, seed=3)
    for c in cases:
        se = math.sqrt(0.2 * 0.8 / (0.9 * c.n))     # Kish ESS of Beta(2, 2) / U(0, 1): 1 / 1.2 N
        assert c.rate == pytest.approx(0.2, abs=4 * se)
        # uniform draws put TARGET.ppf(0.2) = 0.2871 below the quantile, not 0.2
        assert np.mean(c.failed) == pytest.approx(TARGET.ppf(0.2), abs=0.02)


def test_mle_recovers_a_known_lognormal_from_weighted_touchdowns():
    mu, sigma = math.log(40.0), 0.3
    fit = fit_failure_curve(synthetic(lognormal(mu, sigma), seed=1), "lognormal", n_boot=50)
    # 5 x 3000 touchdowns, P 0.05-33 %: the MC error of mu is ~ 0.02, of sigma ~ 5 %
    assert fit.params["mu"] == pytest.approx(mu, abs=0.06)
    assert fit.params["sigma"] == pytest.approx(sigma, rel=0.15)
    assert fit.params["median"] == pytest.approx(math.exp(fit.params["mu"]), rel=1e-12)


def test_mle_recovers_a_known_exponential_trend_and_weibull():
    a, b = 0.002, 0.1
    fit = fit_failure_curve(synthetic(trend(a, b), seed=2), "trend", n_boot=50)
    assert fit.params["b"] == pytest.approx(b, abs=0.015)
    assert fit.params["a"] == pytest.approx(a, rel=0.35)
    k, lam = 5.0, 45.0
    wb = fit_failure_curve(synthetic(lambda s: 1 - np.exp(-(s / lam) ** k), seed=4), "weibull", n_boot=50)
    assert wb.params["k"] == pytest.approx(k, rel=0.15) and wb.params["lambda"] == pytest.approx(lam, rel=0.05)


def test_unit_weights_give_the_ordinary_bernoulli_mle():
    """Weights 1: the fit is the plain maximum likelihood over the individual touchdowns, computed
    here independently (per-touchdown log-likelihood, another optimiser)."""
    cases = synthetic(lognormal(math.log(35.0), 0.25), n=800, seed=5, weighted=False)
    s = np.concatenate([np.full(c.n, c.slope_deg) for c in cases])
    y = np.concatenate([c.failed for c in cases])

    def nll(th):
        eta = th[0] + th[1] * np.log(s)
        return -np.sum(np.where(y, special.log_ndtr(eta), special.log_ndtr(-eta)))

    ref = optimize.minimize(nll, [-10.0, 3.0], method="Nelder-Mead",
                            options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 20000, "maxfev": 40000}).x
    fit = fit_failure_curve(cases, "lognormal", n_boot=20)
    assert fit.params["sigma"] == pytest.approx(1.0 / ref[1], rel=1e-5)
    assert fit.params["mu"] == pytest.approx(-ref[0] / ref[1], rel=1e-6)
    # rescaling one case's weights (the normalisation to N_k) changes nothing
    scaled = [CaseFailures(c.slope_deg, c.weights * (7.0 if i == 2 else 1.0), c.failed) for i, c in enumerate(cases)]
    assert fit_failure_curve(scaled, "lognormal", n_boot=20).params == pytest.approx(fit.params, rel=1e-9)


def test_band_is_deterministic_above_the_estimate_and_covers_the_truth():
    truth = lognormal(math.log(40.0), 0.3)
    s = np.array(SLOPES)
    covered, reps = 0, 20
    for seed in range(reps):
        fit = fit_failure_curve(synthetic(truth, n=600, seed=100 + seed), "lognormal", n_boot=100, seed=7)
        assert np.all(fit.upper(s) >= fit(s) - 1e-12)
        covered += bool(fit.upper(np.array([30.0]))[0] >= truth(30.0))
    # pointwise one-sided 95 %: 19 of 20 expected; at least 16 (binomial P(<= 15) = 0.3 %)
    assert covered >= 16
    again = [fit_failure_curve(synthetic(truth, n=600, seed=100), "lognormal", n_boot=100, seed=7).band_upper
             for _ in range(2)]
    np.testing.assert_array_equal(again[0], again[1])
    other = fit_failure_curve(synthetic(truth, n=600, seed=100), "lognormal", n_boot=100, seed=8).band_upper
    assert not np.array_equal(other, again[0])


def test_a_flat_failure_rate_is_refused_naming_group_and_mode():
    """A constant 5 % at every slope: the lognormal runs off (sigma and median to infinity)."""
    with pytest.raises(CurveRejected, match=r"group G mode instability: lognormal .*(leaves the data's range|does not "
                                            r"increase)"):
        fit_failure_curve(synthetic(lambda s: 0.05, seed=9), "lognormal", n_boot=20, where="group G mode instability")


def test_floor_only_points_are_refused_the_readme_sigma_26():
    """The B05-R-L case of README: a QQ fit to zero-failure floors, sigma 26, median far beyond 35 deg."""
    with pytest.raises(CurveRejected, match=r"group LEM-B05-R-L mode instability: lognormal fit leaves the data's "
                                            r"range: median .* sigma 26"):
        check_curve("lognormal", {"mu": 60.0, "sigma": 26.0, "median": math.exp(60.0)}, SLOPES,
                    "group LEM-B05-R-L mode instability")
    # in range: the thesis's Table 8-4 curve (mu 3.3158, sigma 0.2081) passes
    check_curve("lognormal", {"mu": 3.3158, "sigma": 0.2081, "median": math.exp(3.3158)}, SLOPES, "t")
    with pytest.raises(CurveRejected, match="steeper than 0.5 /deg"):
        check_curve("trend", {"a": 1e-12, "b": 0.8}, SLOPES, "t")
    with pytest.raises(CurveRejected, match="reaches 1"):
        check_curve("trend", {"a": 0.5, "b": 0.1}, SLOPES, "t")
    assert MAX_LOG_SIGMA == 2.0


def test_no_failure_and_one_slope_are_refused():
    with pytest.raises(CurveRejected, match="no failure observed"):
        fit_failure_curve(synthetic(lambda s: 0.0), "trend", n_boot=20)
    with pytest.raises(CurveRejected, match="needs >= 2 distinct slopes"):
        fit_failure_curve(synthetic(lambda s: 0.1, slopes=(20.0,)), "trend", n_boot=20)
    with pytest.raises(ValueError, match="weights must be finite"):
        CaseFailures(10.0, np.array([1.0, -1.0]), np.array([True, False]))


def test_a_flat_case_enters_a_cdf_fit_only_without_failures():
    truth = lognormal(math.log(40.0), 0.3)
    with_flat = synthetic(truth, seed=1, slopes=(0.0, *SLOPES))      # P(0) = 0: no failure drawn there
    assert with_flat[0].rate == 0.0
    fit = fit_failure_curve(with_flat, "lognormal", n_boot=20)
    assert fit.params == pytest.approx(fit_failure_curve(with_flat[1:], "lognormal", n_boot=20).params, rel=1e-12)
    assert list(fit.slopes) == list(SLOPES)
    with pytest.raises(CurveRejected, match="failures at 0 deg, where a lognormal CDF of the slope is 0"):
        fit_failure_curve(synthetic(lambda s: 0.01 + truth(s), seed=1, slopes=(0.0, *SLOPES)), "lognormal", n_boot=20)
