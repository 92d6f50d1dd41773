"""QQ-regression identification of 6.3.1 (eq. 6.18-6.20) and its domain check."""

import numpy as np
import pytest
from scipy import stats

from landsafe.stats.distribution_identification import identify_distribution


def test_identifies_lognormal_and_recovers_parameters():
    y = stats.lognorm(s=0.25, scale=0.05).ppf((np.arange(400) + 0.5) / 400)
    res = identify_distribution(y, None, support="positive")
    assert res.best == "lognormal"
    ln = res.candidates["lognormal"]
    assert ln.r > 0.999 and ln.params["mu_L"] == pytest.approx(np.log(0.05), abs=0.01)
    assert ln.params["sigma"] == pytest.approx(0.25, rel=0.02)
    assert res.candidates["normal"].status == "ok" and not res.candidates["normal"].domain_match


def test_weighted_identification_of_normal_clearance():
    # uniform samples re-weighted by a normal density identify that normal (eq. 6.8 + 6.18)
    rng = np.random.default_rng(3)
    y = rng.uniform(0.4, 0.7, 3000)
    w = stats.norm(0.548, 0.0148).pdf(y)
    res = identify_distribution(y, w, support="real")
    assert res.best == "normal"
    n = res.candidates["normal"]
    assert n.params["mu"] == pytest.approx(0.548, abs=0.002)
    assert n.params["sigma"] == pytest.approx(0.0148, rel=0.1)
    assert n.frozen().mean() == pytest.approx(n.params["mu"])


def test_weibull_and_exponential():
    y = stats.weibull_min(c=2.5, scale=0.1).ppf((np.arange(300) + 0.5) / 300)
    res = identify_distribution(y, None, support="positive")
    assert res.best == "weibull"
    assert res.candidates["weibull"].params["tau"] == pytest.approx(2.5, rel=0.02)
    assert res.candidates["weibull"].params["scale"] == pytest.approx(0.1, rel=0.02)
    e = identify_distribution(stats.expon(scale=0.2).ppf((np.arange(300) + 0.5) / 300), None, "positive")
    assert e.candidates["exponential"].params["lambda"] == pytest.approx(5.0, rel=0.05)
    assert e.candidates["exponential"].r > 0.99


def test_failing_candidates_get_a_status_not_an_exception():
    # strokes with exact zeros (no stroke) and a NaN (failed run)
    y = np.r_[np.zeros(5), np.linspace(0.01, 0.1, 50), np.nan]
    res = identify_distribution(y, None, support="positive")
    for name in ("lognormal", "weibull", "exponential"):
        assert res.candidates[name].status == "domain_error"
    assert res.candidates["normal"].status == "ok" and res.best is None
    assert res.n == 55
    few = identify_distribution([1.0, 1.0, 1.0], None)
    assert {c.status for c in few.candidates.values()} == {"degenerate"}
    none = identify_distribution([np.nan, np.nan], None)
    assert {c.status for c in none.candidates.values()} == {"no_data"} and none.best is None
    assert none.n == 0 and all(name == c.name and "positive total weight" in c.reason
                               for name, c in none.candidates.items())
    with pytest.raises(ValueError, match=r"unknown candidate distribution\(s\) \['gamma'\]"):
        identify_distribution(y, None, candidates=("normal", "gamma"))
    with pytest.raises(ValueError, match="support must be 'real' or 'positive', got 'unit'"):
        identify_distribution(y, None, support="unit")


def test_zero_weight_samples_are_not_plotted():
    y = np.r_[np.linspace(1, 2, 20), 100.0]
    w = np.r_[np.ones(20), 0.0]
    res = identify_distribution(y, w)
    assert res.candidates["normal"].qq_x.max() == pytest.approx(2.0)


@pytest.mark.parametrize("name, law", [
    ("normal", stats.norm(loc=0.5, scale=0.2)),
    ("lognormal", stats.lognorm(s=0.4, scale=0.08)),
    ("weibull", stats.weibull_min(c=1.7, scale=0.3)),
    ("exponential", stats.expon(scale=0.25)),
])
def test_frozen_distribution_is_the_fitted_equation(name, law):
    """frozen() is the CDF of eq. 6.18-6.20 with the fitted parameters; on samples at the Hazen
    midpoints of the law (F_i = (i + 1/2) / n, the plotting positions) that is the law itself."""
    y = law.ppf((np.arange(200) + 0.5) / 200)
    fit = identify_distribution(y, None, "positive" if name != "normal" else "real").candidates[name]
    p = fit.params
    x = np.array([0.05, 0.2, 0.4, 0.9])
    closed = {
        "normal": lambda x: stats.norm.cdf((x - p["mu"]) / p["sigma"]),                    # 6.18
        "lognormal": lambda x: stats.norm.cdf((np.log(x) - p["mu_L"]) / p["sigma"]),      # 6.19
        "weibull": lambda x: 1.0 - np.exp(-p["lambda"] * x ** p["tau"]),                  # 6.20
        "exponential": lambda x: 1.0 - np.exp(-p["lambda"] * x),                          # 6.20, tau = 1
    }[name]
    np.testing.assert_allclose(fit.frozen().cdf(x), closed(x), rtol=1e-12)
    tol = 0.02 if name == "exponential" else 1e-9  # the exponential's line through the origin is a fit
    np.testing.assert_allclose(fit.frozen().cdf(x), law.cdf(x), rtol=tol, atol=tol)


def test_frozen_is_none_unless_fitted():
    res = identify_distribution(np.r_[0.0, np.linspace(0.01, 0.1, 20)], None, support="positive")
    assert res.candidates["lognormal"].status == "domain_error" and res.candidates["lognormal"].frozen() is None
    assert res.candidates["normal"].frozen() is not None


def test_records_carry_status_reason_domain_r_params_and_the_qq_plot_on_request():
    y = stats.norm(loc=0.5, scale=0.1).ppf((np.arange(50) + 0.5) / 50)
    res = identify_distribution(y, None, support="real", candidates=("normal", "lognormal"))
    d = res.to_dict()
    assert set(d) == {"best", "n", "candidates"} and (d["best"], d["n"]) == ("normal", 50)
    normal = res.candidates["normal"]
    assert normal.to_dict() == {"status": "ok", "reason": "", "domain_match": True, "r": normal.r,
                                "params": normal.params}
    qq = normal.to_dict(with_qq=True)["qq"]
    assert qq == {"x": normal.qq_x.tolist(), "y": normal.qq_y.tolist()} and len(qq["x"]) == 50
    assert d["candidates"]["lognormal"]["domain_match"] is False and "qq" not in d["candidates"]["lognormal"]


def test_candidate_records_for_too_few_values_and_the_wrong_domain():
    three = identify_distribution([0.1, 0.2, 0.4], None, support="positive").candidates
    assert {c.status for c in three.values()} == {"ok"}                     # three distinct values suffice
    ln = three["lognormal"]
    assert ln.params["median"] == pytest.approx(np.exp(ln.params["mu_L"]), rel=1e-15)
    two = identify_distribution([0.1, 0.2], None, support="positive").candidates["weibull"]
    assert (two.name, two.status, two.domain_match) == ("weibull", "degenerate", True)
    assert two.reason == "needs >= 3 distinct values with positive weight (got 2)"
    assert two.qq_x.size == 2 and two.qq_y.size == 2
    bad = identify_distribution([0.0, 0.1, 0.2, 0.3], None, support="positive").candidates["lognormal"]
    assert (bad.name, bad.status, bad.reason, bad.domain_match) == (
        "lognormal", "domain_error", "lognormal needs values > 0 (min 0)", True)


def test_wide_laws_have_qq_slopes_below_one_and_still_fit():
    """sigma = 3 (normal) and tau = 0.7 (Weibull): QQ slopes 1/3 and 0.7 are increasing lines."""
    y = stats.norm(loc=1.0, scale=3.0).ppf((np.arange(100) + 0.5) / 100)
    normal = identify_distribution(y, None).candidates["normal"]
    assert normal.status == "ok" and normal.params == pytest.approx({"mu": 1.0, "sigma": 3.0}, rel=1e-9)
    y = stats.weibull_min(c=0.7, scale=2.0).ppf((np.arange(100) + 0.5) / 100)
    weib = identify_distribution(y, None, "positive").candidates["weibull"]
    assert weib.status == "ok" and weib.params["tau"] == pytest.approx(0.7, rel=1e-9)
    assert weib.params["scale"] == pytest.approx(2.0, rel=1e-9)
