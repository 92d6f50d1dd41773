"""eq. 6.9/6.10 edge cases: all-safe, all-fail, zero weights, NaN (failed runs), ties, the three bases."""

import numpy as np
import pytest
from scipy import stats

from landsafe.stats.exceedance import clopper_pearson_upper, exceedance_probability, kish_ess, wald_t_bound
from landsafe.stats.weighted_ecdf import weighted_ecdf


def test_all_safe_and_all_fail():
    y = np.linspace(0.1, 1.0, 50)
    safe = exceedance_probability(y, None, limit=0.0, side="below")
    assert safe.estimate == 0.0 and safe.upper_bound_wald == 0.0  # eq. 6.10 collapses at P = 0 ...
    # ... the bound used is w_max (1 - (1 - c)^(1/N)), w_max = 1 for unweighted draws from p
    assert safe.upper_bound == safe.upper_bound_in_box == pytest.approx(1 - 0.05 ** (1 / 50), rel=1e-12)
    assert safe.bound_rule == "zero_failure_w_max" and safe.n_exceeding == 0 and safe.w_max == 1.0
    fail = exceedance_probability(y, None, limit=2.0, side="below")
    assert fail.estimate == 1.0 and fail.upper_bound == 1.0


def test_equal_weights_give_clopper_pearson_on_n():
    """Equal weights: n* = N exactly, so the event bound is the exact binomial bound of k of N."""
    y = np.r_[np.zeros(10), np.ones(90)]
    r = exceedance_probability(y, np.full(100, 3.0), limit=0.0, side="below")
    assert r.estimate == pytest.approx(0.1) and r.n == 100 and r.ess == pytest.approx(100)
    assert r.n_star == pytest.approx(100, rel=1e-12) and r.bound_rule == "clopper_pearson_event"
    assert r.upper_bound == pytest.approx(stats.beta.ppf(0.95, 11, 90), rel=1e-10)
    assert r.upper_bound_wald == pytest.approx(0.1 + stats.t.ppf(0.95, 99) * np.sqrt(0.1 * 0.9 / 100))
    assert r.unweighted_estimate == pytest.approx(0.1) and r.n_exceeding == 10
    # the thesis's rule on N: the larger of eq. 6.10 and Clopper-Pearson on N
    n = exceedance_probability(y, np.full(100, 3.0), limit=0.0, side="below", sample_size="n")
    assert n.upper_bound == max(n.upper_bound_wald, stats.beta.ppf(0.95, 11, 90))


def test_ess_basis_is_eq_6_10_on_kish_ess():
    rng = np.random.default_rng(1)
    y = rng.uniform(size=400)
    w = rng.exponential(size=400) ** 2
    r = exceedance_probability(y, w, limit=0.2, side="below", sample_size="ess")
    assert r.ess == pytest.approx(kish_ess(w)) and r.ess < r.n and r.bound_sample_size == r.ess
    assert r.upper_bound_wald == pytest.approx(wald_t_bound(r.estimate, r.ess, 0.95))
    n = exceedance_probability(y, w, 0.2, "below", sample_size="n")
    assert n.bound_sample_size == 400 and r.upper_bound > n.upper_bound > r.estimate


def test_zero_exceedances_bound_scales_with_w_max_on_n():
    """0 of N: exactly w_max (1 - (1 - c)^(1/N)), whatever the sampled weights; ESS and N bases on request."""
    rng = np.random.default_rng(3)
    w = rng.exponential(size=300)
    y = np.full(300, 0.01)
    with pytest.raises(ValueError, match="w_max"):
        exceedance_probability(y, w, limit=0.05, side="above")
    r = exceedance_probability(y, w, limit=0.05, side="above", w_max=2.5, outside_mass=1e-3)
    assert r.estimate == 0.0 and r.bound_sample_size == 300
    assert r.upper_bound_in_box == pytest.approx(2.5 * (1.0 - 0.05 ** (1.0 / 300)), rel=1e-12)
    assert r.upper_bound == pytest.approx(r.upper_bound_in_box + 1e-3, rel=1e-12)
    ess = exceedance_probability(y, w, limit=0.05, side="above", sample_size="ess")
    assert ess.upper_bound == pytest.approx(1.0 - 0.05 ** (1.0 / ess.ess), rel=1e-12)
    n = exceedance_probability(y, w, limit=0.05, side="above", sample_size="n", confidence=0.9)
    assert n.upper_bound == pytest.approx(1.0 - 0.1 ** (1.0 / 300), rel=1e-12)
    assert exceedance_probability(y, w, 0.05, "above", w_max=1e3).upper_bound == 1.0   # capped


def test_few_exceedances_take_the_exact_bound():
    """1 of 300: eq. 6.10 under-covers (0.89 %), the Clopper-Pearson bound (1.57 %) is used."""
    y = np.r_[1.0, np.zeros(299)]
    r = exceedance_probability(y, None, limit=0.5, side="above", sample_size="n")
    assert r.n_exceeding == 1 and r.bound_rule == "clopper_pearson"
    assert r.upper_bound == pytest.approx(stats.beta.ppf(0.95, 2, 299)) and r.upper_bound > r.upper_bound_wald
    assert exceedance_probability(y, None, limit=0.5, side="above").upper_bound == pytest.approx(r.upper_bound)


def test_zero_weights_count_in_n_not_in_p():
    y = np.array([-1.0, -1.0, 1.0, 1.0])
    r = exceedance_probability(y, [0.0, 0.0, 1.0, 1.0], limit=0.0, side="below", w_max=2.0)
    assert r.estimate == 0.0 and r.n == 4 and r.ess == pytest.approx(2.0)
    assert r.upper_bound == pytest.approx(min(1.0, 2.0 * (1 - 0.05 ** 0.25)))   # the zero-weight hits are not failures
    with pytest.raises(ValueError, match="positive total weight"):
        exceedance_probability(y, np.zeros(4), 0.0)
    with pytest.raises(ValueError, match=">= 0"):
        exceedance_probability(y, [1, -1, 1, 1], 0.0)


def test_nan_from_failed_runs():
    y = np.array([0.5, np.nan, 0.7, 0.9])
    conservative = exceedance_probability(y, None, limit=0.0, side="below")
    assert conservative.estimate == pytest.approx(0.25) and conservative.n_missing == 1
    omitted = exceedance_probability(y, None, limit=0.0, side="below", missing="omit")
    assert omitted.estimate == 0.0 and omitted.n == 3 and omitted.n_missing == 1


def test_ties_at_the_limit_count_as_exceedance():
    y = np.array([0.0, 0.0, 0.1, 0.2])  # "d_stab <= 0", "stroke >= limit"
    assert exceedance_probability(y, None, 0.0, "below").estimate == pytest.approx(0.5)
    assert exceedance_probability(y, None, 0.2, "above").estimate == pytest.approx(0.25)
    e = weighted_ecdf(y, [1, 2, 3, 4])
    assert e.x.tolist() == [0.0, 0.1, 0.2] and e.p == pytest.approx([0.3, 0.3, 0.4])
    assert e(0.0) == pytest.approx(0.3) and e(-1) == 0.0 and e(5) == pytest.approx(1.0)


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="side"):
        exceedance_probability([1.0], None, 0.0, side="left")
    with pytest.raises(ValueError, match="differ in length"):
        exceedance_probability([1.0, 2.0], [1.0], 0.0)


def test_kish_ess_of_normalised_and_zero_weights():
    """(sum w)^2 / sum w^2 is scale-free: normalised weights (sum w^2 < 1) give the same ESS."""
    assert kish_ess([0.5, 0.25, 0.25]) == pytest.approx(1 / (0.25 + 2 * 0.0625)) == kish_ess([2.0, 1.0, 1.0])
    assert kish_ess([0.0, 0.0]) == 0.0


def test_bound_terms_at_their_smallest_sample_sizes():
    # eq. 6.10 needs n - 1 >= 1 degrees of freedom: at n = 2 it is the t bound with one, below it 1
    assert wald_t_bound(0.01, 2, 0.95) == pytest.approx(0.01 + stats.t.ppf(0.95, 1) * np.sqrt(0.0099 / 2))
    assert wald_t_bound(0.01, 1.5, 0.95) == 1.0 and wald_t_bound(0.5, 2, 0.95) == 1.0  # clipped to 1
    # one sample, none beyond: 1 - (1 - c)^(1/1) = c; no sample: no information
    assert clopper_pearson_upper(0.0, 1, 0.95) == pytest.approx(0.95) and clopper_pearson_upper(0.0, 0, 0.95) == 1.0


def test_record_names_its_basis_rule_and_size():
    y = np.r_[np.zeros(90), np.ones(10)]  # 90 of 100 beyond: eq. 6.10 is above the exact bound
    r = exceedance_probability(y, np.full(100, 1 / 128), limit=0.0, sample_size="n")
    assert r.estimate == pytest.approx(0.9) and r.ess == pytest.approx(100)
    assert r.bound_basis == "n" and r.bound_rule == "eq_6_10" and r.upper_bound == r.upper_bound_wald
    assert r.confidence == 0.95 and r.bound_sample_size == 100
    e = exceedance_probability(y, np.full(100, 1 / 128), limit=0.0)
    assert e.bound_basis == "event" and e.bound_rule == "clopper_pearson_event"


@pytest.mark.parametrize("kwargs, match", [({"confidence": 0.0}, "confidence"), ({"confidence": 1.0}, "confidence"),
                                           ({"sample_size": "N"}, "sample_size"), ({"missing": "drop"}, "missing"),
                                           ({"limit": np.inf}, "limit")])
def test_bad_options_are_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        exceedance_probability([1.0, 2.0], None, **({"limit": 0.0} | kwargs))


def test_ecdf_of_weights_below_one_ends_at_exactly_one():
    """F is a distribution function: weights of any scale (here total < 1), and the cumulative sum
    that rounds above 1 is held at 1; the record keeps the total weight and the NaN count."""
    rng = np.random.default_rng(0)
    w = next(w for w in (rng.uniform(0.0, 1.0, 7) for _ in range(100)) if np.cumsum(w / w.sum())[-1] > 1.0)
    e = weighted_ecdf(np.r_[np.arange(7.0), np.nan], np.r_[w / 8, 1.0])
    assert e.F[-1] == 1.0 and np.all(e.F <= 1.0) and e.total_weight == pytest.approx(w.sum() / 8)
    assert e.n == 7 and e.n_missing == 1 and e.p == pytest.approx(w / w.sum())
    with pytest.raises(ValueError, match="finite"):
        weighted_ecdf([1.0, 2.0], [1.0, np.nan])
