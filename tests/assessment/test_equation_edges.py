"""Edges of eq. 8.1-8.7: the fewest inliers with a t quantile, non-integer and huge inlier counts,
slopes below 1 deg, a zero residual-clearance sigma, missing sigmas, and the argument checks."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from landsafe.assessment.contact import contact_probability, residual_clearance
from landsafe.assessment.instability import _MAX_TABLE_DOF, lognormal_instability, slope_confidence_bounds
from landsafe.assessment.stroke import stroke_exceedance_probability


@pytest.mark.parametrize("eta", [
    np.array([1.0, 2.0, 3.0, 20.0]),                  # integer counts: the tabulated quantiles
    np.array([2.0, 9.5, 20.0, 1.5]),                  # a non-integer count: scipy for all
    np.array([2.0, _MAX_TABLE_DOF + 1.0, 20.0, 1.0]),  # the largest tabulated dof
    np.array([2.0, _MAX_TABLE_DOF + 2.0, 20.0, 1.0]),  # beyond the table
])
@pytest.mark.parametrize("confidence", [0.95, 0.8])
def test_slope_bounds_use_the_one_sided_t_quantile_of_eta_minus_one_dof(eta, confidence):
    s, sig = np.full(4, 10.0), np.full(4, 2.0)
    lo, up = slope_confidence_bounds(s, sig, eta, confidence)
    with np.errstate(invalid="ignore"):
        t = stats.t.ppf(confidence, np.where(eta >= 2, eta - 1, np.nan))  # eta = 2: one dof, the fewest
    np.testing.assert_allclose(up, s + sig / np.sqrt(eta) * t, rtol=1e-12, equal_nan=True)
    np.testing.assert_allclose(lo, np.maximum(s - sig / np.sqrt(eta) * t, 0.0), rtol=1e-12, equal_nan=True)
    assert np.isnan(up[eta < 2]).all() and np.isnan(lo[eta < 2]).all()
    assert np.isfinite(up[eta >= 2]).all()


def test_slope_bounds_refuse_a_negative_sigma_and_a_confidence_outside_0_1():
    with pytest.raises(ValueError, match="slope_sigma_deg must be >= 0"):
        slope_confidence_bounds([10.0], [-0.1], [9])
    for c in (0.0, 1.0, 1.5):
        with pytest.raises(ValueError, match=r"confidence must lie in \(0, 1\)"):
            slope_confidence_bounds([10.0], [1.0], [9], c)


def test_lognormal_instability_below_one_degree_and_at_zero():
    s = np.array([0.0, 0.5, 0.9, 3.0])
    p = lognormal_instability(s, 0.0, 1.0)                     # median 1 deg
    np.testing.assert_allclose(p, [0.0, *stats.norm.cdf(np.log(s[1:]))], rtol=1e-12)


def test_contact_in_the_deterministic_limit_and_with_a_missing_sigma():
    # sigma_gc = sigma_R = 0: contact exactly when the clearance mu_gc - R is <= 0 (eq. 8.7)
    p = contact_probability(np.array([0.4, 0.5, 0.6]), np.zeros(3), 0.5, 0.0)
    np.testing.assert_array_equal(p, [0.0, 1.0, 1.0])
    # a pixel without sigma_R (or R) is unassessed, not decided by the sign of its clearance
    p = contact_probability(np.array([0.6, np.nan, 0.1]), np.array([np.nan, 0.05, 0.05]), 0.5, 0.1)
    assert np.isnan(p[0]) and np.isnan(p[1]) and p[2] == pytest.approx(stats.norm.cdf(-0.4 / np.hypot(0.1, 0.05)))
    with pytest.raises(ValueError, match=r"sigma_gc must be >= 0, got -0\.1"):
        residual_clearance([0.1], [0.05], 0.5, -0.1)
    with pytest.raises(ValueError, match="roughness_sigma_m must be >= 0"):
        residual_clearance([0.1], [-0.05], 0.5, 0.1)


def test_stroke_trend_with_a_zero_scale_and_a_negative_one():
    np.testing.assert_array_equal(stroke_exceedance_probability(np.array([0.0, 30.0]), 0.0, 0.2), [0.0, 0.0])
    with pytest.raises(ValueError, match=r"trend coefficient a must be >= 0 \(a probability scale\), got -0\.001"):
        stroke_exceedance_probability(np.array([10.0]), -1e-3, 0.2)
