"""The event bounds of SPEC-INDEX "6.10 bounds": Korn-Graubard n*, the w_max zero-failure rule,
the GNC mass outside the box, and their coverage where the Kish-ESS bound fails."""

import numpy as np
import pytest
from scipy import stats

from landsafe.campaigns.config import MIXTURE_RANGES
from landsafe.campaigns.proposal import Proposal
from landsafe.campaigns.sampling import CONDITIONS, ranges_si
from landsafe.stats.config import GncConfig, StatisticsConfig
from landsafe.stats.exceedance import event_bound, event_effective_size, zero_failure_bound
from landsafe.stats.weights import gnc_distributions, max_weight, outside_mass, sample_weights


def test_effective_size_known_answers():
    # equal weights: n* = N whatever the event
    assert event_effective_size(np.r_[np.ones(7, bool), np.zeros(93, bool)], np.full(100, 2.0)) == pytest.approx(100)
    # by hand: w~ = (0.4, 0.2, 0.2, 0.2), event = sample 0: P = 0.4,
    # sum w~^2 (1 - P)^2 = 0.16 * 0.36 + 3 * 0.04 * 0.16 = 0.0768, n* = 0.24 / 0.0768 = 3.125
    hit, w = np.array([True, False, False, False]), np.array([2.0, 1.0, 1.0, 1.0])
    assert event_effective_size(hit, w) == pytest.approx(3.125, rel=1e-12)
    r = event_bound(hit, w, 0.95, w_max=2.0)
    assert r.n_star == pytest.approx(3.125) and r.estimate == pytest.approx(0.4)
    assert r.upper_bound == pytest.approx(stats.beta.ppf(0.95, 0.4 * 3.125 + 1, 3.125 - 0.4 * 3.125), rel=1e-10)
    # a tail event of small weights has n* > N (here about 10 N): capped at N (Korn-Graubard)
    w = np.r_[0.1, np.ones(299)]
    hit = np.r_[True, np.zeros(299, bool)]
    wn = w / w.sum()
    p = wn[0]
    uncapped = p * (1 - p) / np.sum(wn ** 2 * (hit - p) ** 2)
    assert uncapped > 5 * 300 and event_effective_size(hit, w) == 300


def test_zero_failure_bound_and_outside_mass_known_answers():
    assert zero_failure_bound(450, 0.95, 1.424) == pytest.approx(1.424 * (1 - 0.05 ** (1 / 450)), rel=1e-12)
    assert zero_failure_bound(300, 0.95, 200.0) == 1.0 and zero_failure_bound(0, 0.95) == 1.0
    r = event_bound(np.zeros(450, bool), np.ones(450), 0.95, w_max=1.424, outside_mass=6.05e-5)
    assert r.upper_bound == pytest.approx(1.424 * (1 - 0.05 ** (1 / 450)) + 6.05e-5, rel=1e-12)
    assert r.upper_bound <= 0.01                                       # item 6: the default's zero-failure bound
    hit = np.r_[np.ones(3, bool), np.zeros(447, bool)]
    for basis in ("event", "n", "ess"):                                # added to every bound
        a = event_bound(hit, None, 0.95, outside_mass=0.0, sample_size=basis)
        b = event_bound(hit, None, 0.95, outside_mass=0.004, sample_size=basis)
        assert b.upper_bound == pytest.approx(a.upper_bound + 0.004, rel=1e-12), basis
    with pytest.raises(ValueError, match="outside_mass"):
        event_bound(hit, None, outside_mass=1.5)
    with pytest.raises(ValueError, match="bound_sample_size"):
        event_bound(hit, None, sample_size="conservative")


def test_the_duplicate_option_value_is_gone():
    assert StatisticsConfig().bound_sample_size == "event"
    with pytest.raises(ValueError, match="bound_sample_size"):
        StatisticsConfig(bound_sample_size="conservative")              # it always equalled "ess"


def _peak_case(n, rng):
    """1-D known answer: q = U(0, 1), p = h on [0, delta) (the weights' peak), l elsewhere.

    With n = 300 and delta = 1 / 600, h = 60: P_p(F) = 0.1 for F = [0, delta), the Kish ESS is
    about 44 and 1 - 0.05^(1/ESS) = 6.6 % < 10 %, while no touchdown falls in F with probability
    (1 - delta)^300 = 0.61: the Kish-ESS bound covers at most 39 % of the time.
    """
    delta, h = 1.0 / 600.0, 60.0
    l = (1.0 - h * delta) / (1.0 - delta)
    x = rng.random(n)
    in_f = x < delta
    return in_f, np.where(in_f, h, l), h, h * delta


def test_zero_failure_bound_at_the_weights_peak():
    """Coverage over 1000 seeds of the bound of P_p(F) for the worst-placed failure region."""
    rng = np.random.default_rng(2026)
    old = new = 0
    seeds = 1000
    for _ in range(seeds):
        hit, w, w_max, truth = _peak_case(300, rng)
        old += event_bound(hit, w, 0.95, sample_size="ess").upper_bound >= truth
        new += event_bound(hit, w, 0.95, w_max=w_max).upper_bound >= truth
    assert old / seeds < 0.5                              # 1 - 0.05^(1/ESS) fails here ...
    assert new / seeds >= 0.95 - 3 * np.sqrt(0.95 * 0.05 / seeds)   # ... w_max (1 - 0.05^(1/N)) holds
    # analytically: with no touchdown in F the new bound is w_max (1 - 0.05^(1/300)) = 59.6 % >= 10 %
    assert zero_failure_bound(300, 0.95, 60.0) > 0.1 > 1 - 0.05 ** (1 / 44)


def test_event_bound_covers_a_tail_event_under_the_default_mixture():
    """v_v > 2.6 m/s (3.6 % under Table 6-1's law) from the default mixture's 450 touchdowns."""
    box = ranges_si(MIXTURE_RANGES)
    q = Proposal("mixture", box, 0.7, GncConfig())
    p = gnc_distributions(GncConfig())
    d = p["v_vertical"]
    truth = (d.sf(2.6) - d.sf(box["v_vertical"][1])) / (d.cdf(box["v_vertical"][1]) - d.cdf(box["v_vertical"][0]))
    w_max, out = max_weight(p, q), outside_mass(p, box)
    rng = np.random.default_rng(5)
    seeds, covered, n_star = 300, 0, []
    for _ in range(seeds):
        x = q.draw(rng.random((450, len(CONDITIONS))), rng.random(450))
        r = event_bound(x["v_vertical"] > 2.6, sample_weights(x, p, box, q), 0.95, w_max, out)
        covered += r.upper_bound >= truth
        n_star.append(r.n_star / r.ess)
    assert covered / seeds >= 0.95 - 3 * np.sqrt(0.95 * 0.05 / seeds)
    assert np.median(n_star) > 1.0                        # the tail event's n* exceeds Kish's ESS


def test_default_sampling_bounds_a_never_failing_case_at_most_1_percent():
    """Item 6 of issue 22: with the default sampling (mixture, alpha 0.7, 450 touchdowns, the wide box)
    a case without a single failure has every 95 % bound <= 1 % (outside mass included), ESS/N >= 0.6."""
    from landsafe.campaigns.aggregate import aggregate_shards
    from landsafe.campaigns.config import SamplingConfig
    from landsafe.campaigns.sampling import sample_conditions
    from landsafe.campaigns.shards import SampleResult, run_shard
    from landsafe.stats.case_statistics import case_statistics

    cfg = SamplingConfig()
    box = ranges_si(cfg.ranges)
    q = Proposal.from_sampling(cfg, box)
    idx = list(range(cfg.n_samples))
    safe = {"stability_distance": 0.5, "ground_clearance": 0.4, "primary_stroke": 0.1, "secondary_tension": 0.0,
            "secondary_compression": 0.0}
    ds = run_shard(sample_conditions(1, "TOY-S10-F-R-L", idx, box, 0.0, q), idx,
                   lambda c: SampleResult("stable", "", safe), {k: ("m", k) for k in safe})
    rec = case_statistics(aggregate_shards([ds], cfg.n_samples, box, q),
                          {"instability": 0.0, "ground_contact": 0.0, "primary_stroke": 0.3,
                           "secondary_tension": 0.05, "secondary_compression": 0.14})
    assert rec["proposal"] == "mixture" and rec["ess"] / cfg.n_samples >= 0.6
    expected = 1.4237 * (1 - 0.05 ** (1 / 450)) + 6.05e-5
    for mode, m in rec["modes"].items():
        assert m["bound_rule"] == "zero_failure_w_max", mode
        assert m["upper_bound"] == pytest.approx(expected, rel=1e-3) and m["upper_bound"] <= 0.01, mode
