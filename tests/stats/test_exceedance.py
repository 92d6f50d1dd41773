"""eq. 6.9/6.10 edge cases: all-safe, all-fail, zero weights, NaN (failed runs), ties, N vs ESS."""

import numpy as np
import pytest
from scipy import stats

from landsafe.stats.exceedance import clopper_pearson_upper, exceedance_probability, kish_ess, wald_t_bound
from landsafe.stats.weighted_ecdf import weighted_ecdf


def test_all_safe_and_all_fail():
    y = np.linspace(0.1, 1.0, 50)
    safe = exceedance_probability(y, None, limit=0.0, side="below")
    assert safe.estimate == 0.0 and safe.upper_bound_wald == 0.0  # eq. 6.10 collapses at P = 0 ...
    # ... the bound used is the exact binomial one: 1 - (1 - c)^(1/N) at zero failures
    assert safe.upper_bound == safe.upper_bound_clopper_pearson == pytest.approx(1 - 0.05 ** (1 / 50), rel=1e-12)
    assert safe.bound_binding == "clopper_pearson" and safe.n_exceeding == 0
    fail = exceedance_probability(y, None, limit=2.0, side="below")
    assert fail.estimate == 1.0 and fail.upper_bound == 1.0 and np.isfinite(fail.upper_bound_clopper_pearson)


def test_eq_6_10_with_t_quantile_and_equal_weights():
    y = np.r_[np.zeros(10), np.ones(90)]
    r = exceedance_probability(y, np.full(100, 3.0), limit=0.0, side="below")
    assert r.estimate == pytest.approx(0.1) and r.n == 100 and r.ess == pytest.approx(100)
    assert r.upper_bound_wald == pytest.approx(0.1 + stats.t.ppf(0.95, 99) * np.sqrt(0.1 * 0.9 / 100))
    # rule: the larger of eq. 6.10 and the exact binomial bound (Beta(k + 1, n - k) quantile, k = 10)
    assert r.upper_bound_clopper_pearson == pytest.approx(stats.beta.ppf(0.95, 11, 90))
    assert r.upper_bound == max(r.upper_bound_wald, r.upper_bound_clopper_pearson)
    assert r.unweighted_estimate == pytest.approx(0.1) and r.n_exceeding == 10


def test_ess_gives_the_more_conservative_bound():
    rng = np.random.default_rng(1)
    y = rng.uniform(size=400)
    w = rng.exponential(size=400) ** 2
    r = exceedance_probability(y, w, limit=0.2, side="below")
    assert r.ess == pytest.approx(kish_ess(w)) and r.ess < r.n
    assert r.bound_basis == "ess" and r.upper_bound_wald == r.upper_bound_ess > r.upper_bound_n > r.estimate
    assert exceedance_probability(y, w, 0.2, "below", sample_size="n").upper_bound_wald == r.upper_bound_n
    assert r.upper_bound >= r.upper_bound_ess


def test_zero_exceedances_bound_on_the_conservative_sample_size():
    """0 of N: exactly 1 - (1 - c)^(1/n_b) with n_b = min(N, ESS) (SPEC-INDEX), never 0."""
    rng = np.random.default_rng(3)
    w = rng.exponential(size=300)
    r = exceedance_probability(np.full(300, 0.01), w, limit=0.05, side="above", confidence=0.95)
    assert r.estimate == 0.0 and r.ess < 300
    assert r.upper_bound == pytest.approx(1.0 - 0.05 ** (1.0 / r.ess), rel=1e-12)
    assert r.upper_bound == pytest.approx(3.0 / r.ess, rel=0.01 * 300 / r.ess)   # the "rule of three"
    n = exceedance_probability(np.full(300, 0.01), w, limit=0.05, side="above", sample_size="n", confidence=0.9)
    assert n.upper_bound == pytest.approx(1.0 - 0.1 ** (1.0 / 300), rel=1e-12)


def test_few_exceedances_take_the_exact_bound():
    """1 of 300: eq. 6.10 under-covers (0.89 %), the Clopper-Pearson bound (1.57 %) is used."""
    y = np.r_[1.0, np.zeros(299)]
    r = exceedance_probability(y, None, limit=0.5, side="above")
    assert r.n_exceeding == 1 and r.bound_binding == "clopper_pearson"
    assert r.upper_bound == pytest.approx(stats.beta.ppf(0.95, 2, 299)) and r.upper_bound > r.upper_bound_wald


def test_zero_weights_count_in_n_not_in_p():
    y = np.array([-1.0, -1.0, 1.0, 1.0])
    r = exceedance_probability(y, [0.0, 0.0, 1.0, 1.0], limit=0.0, side="below")
    assert r.estimate == 0.0 and r.n == 4 and r.ess == pytest.approx(2.0)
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


def test_record_names_its_basis_binding_and_t_quantile():
    y = np.r_[np.zeros(90), np.ones(10)]  # 90 of 100 beyond: eq. 6.10 is above the exact bound
    r = exceedance_probability(y, np.full(100, 1 / 128), limit=0.0)  # total weight < 1 (binary-exact ESS = N)
    assert r.estimate == pytest.approx(0.9) and r.ess == pytest.approx(100)
    assert r.bound_basis == "n" and r.bound_binding == "wald" and r.upper_bound == r.upper_bound_wald
    assert r.t_quantile == pytest.approx(stats.t.ppf(0.95, 99)) and r.confidence == 0.95
    assert exceedance_probability(y, None, limit=0.0, sample_size="n").bound_basis == "n"
    e = exceedance_probability(y, np.full(100, 1 / 128), limit=0.0, sample_size="ess", confidence=0.9)
    assert e.bound_basis == "ess" and e.t_quantile == pytest.approx(stats.t.ppf(0.9, 99))
    two = exceedance_probability([0.0, 1.0], None, limit=0.5)  # n_b = 2: one degree of freedom
    assert two.t_quantile == pytest.approx(stats.t.ppf(0.95, 1))
    one = exceedance_probability([0.0, 1.0], [1.0, 1e-9], limit=0.5)  # ESS ~ 1: no t quantile
    assert one.bound_basis == "ess" and np.isnan(one.t_quantile)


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
