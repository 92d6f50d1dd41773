"""The worked example of thesis 6.1: Rayleigh(2.4) through y = -0.05 x^2 + 1.8 -> P_fail = 0.0439."""

import numpy as np
import pytest
from scipy import stats

from landsafe.stats.exceedance import exceedance_probability
from landsafe.stats.weighted_ecdf import weighted_ecdf

SIGMA_X, A, C = 2.4, -0.05, 1.8
P_TRUE = float(np.exp(C / (2 * A * SIGMA_X**2)))  # eq. 6.7 at y = 0


def g(x):
    return A * x**2 + C  # eq. 6.4


def estimate(x):
    return exceedance_probability(g(x), stats.rayleigh(scale=SIGMA_X).pdf(x), limit=0.0, side="below")


def test_analytic_reference_value():
    assert P_TRUE == pytest.approx(0.0439, abs=5e-5)


def test_n300_equally_distributed_samples_within_0005():
    # 6.1: "equally distributed, but not necessarily equi-distant inputs": one uniform draw per
    # equal-width stratum of [0, 10].
    n = 300
    rng = np.random.default_rng(61)
    x = (np.arange(n) + rng.uniform(size=n)) * 10.0 / n
    res = estimate(x)
    assert abs(res.estimate - P_TRUE) < 0.005
    assert res.estimate < res.upper_bound < 1.0
    # the ECDF of eq. 6.9 at y = 0 is the same number
    assert weighted_ecdf(g(x), stats.rayleigh(scale=SIGMA_X).pdf(x))(0.0) == pytest.approx(res.estimate)


def test_error_shrinks_with_n_for_iid_uniform_samples():
    rms = []
    for n in (100, 1000, 10000):
        errors = [estimate(np.random.default_rng(seed).uniform(0.0, 10.0, n)).estimate - P_TRUE for seed in range(30)]
        rms.append(float(np.sqrt(np.mean(np.square(errors)))))
    assert rms[0] > rms[1] > rms[2]
    # Monte-Carlo rate: about sqrt(10) per decade of N
    assert 2.0 < rms[0] / rms[1] < 5.0 and 2.0 < rms[1] / rms[2] < 5.0
    # i.i.d. N = 300 (the sampling shell): RMS error of the order of the 0.005 target
    errors = [estimate(np.random.default_rng(seed).uniform(0.0, 10.0, 300)).estimate - P_TRUE for seed in range(30)]
    assert np.sqrt(np.mean(np.square(errors))) < 0.01


def test_bound_covers_truth_at_stated_confidence():
    covered = [estimate(np.random.default_rng(seed).uniform(0.0, 10.0, 300)).upper_bound >= P_TRUE
               for seed in range(100)]
    assert np.mean(covered) >= 0.9
