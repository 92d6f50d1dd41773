"""The sampling proposal (SPEC-INDEX "6.2 sampling"): shell unchanged, mixture draws, ESS/N, w_max,
re-weighting to a changed GNC law, and q read from the campaign."""

import math

import numpy as np
import pytest
from scipy import integrate, stats

from landsafe.campaigns.aggregate import aggregate_shards
from landsafe.campaigns.config import MIXTURE_RANGES, TABLE_6_1_RANGES, SamplingConfig
from landsafe.campaigns.proposal import Proposal
from landsafe.campaigns.sampling import CONDITIONS, ranges_si, sample_conditions
from landsafe.campaigns.shards import SampleResult, run_shard
from landsafe.stats.case_statistics import case_sampling
from landsafe.stats.config import GncConfig
from landsafe.stats.exceedance import exceedance_probability, kish_ess
from landsafe.stats.weights import gnc_distributions, max_weight, outside_mass, sample_weights

SHELL_BOX = ranges_si(TABLE_6_1_RANGES)
BOX = ranges_si(MIXTURE_RANGES)
TABLE_6_1 = gnc_distributions(GncConfig())
#: a changed GNC law: softer, steadier touchdowns (v_v 1.8 +- 0.6, pitch/yaw 3 sigma 3 deg, v_h 3 sigma 0.8)
CHANGED = GncConfig(v_vertical={"distribution": "normal", "mean": 1.8, "three_sigma": 0.6},
                    v_horizontal={"distribution": "rayleigh", "three_sigma": 0.8},
                    pitch={"distribution": "normal", "mean": 0.0, "three_sigma": 3.0},
                    yaw={"distribution": "normal", "mean": 0.0, "three_sigma": 3.0})


def mixture(alpha=0.7, box=BOX):
    return Proposal("mixture", box, alpha, GncConfig())


def draws(proposal, n, seed):
    """n independent draws of q (vectorised; the same map as sample_conditions)."""
    rng = np.random.default_rng(seed)
    return proposal.draw(rng.random((n, len(CONDITIONS))), rng.random(n))


def test_shell_samples_are_bit_identical_to_the_proposal_free_draws():
    shell = Proposal.from_sampling(SamplingConfig(proposal="shell"), SHELL_BOX)
    a = sample_conditions(3, "RLL-S15-C40-R-L", range(200), SHELL_BOX, 2.0)
    b = sample_conditions(3, "RLL-S15-C40-R-L", range(200), SHELL_BOX, 2.0, shell)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    # the mixture keeps the shell's uniform numbers: its uniform-component samples are the shell's
    # samples on the same box, bit for bit, and the positions are the same for every sample
    wide = sample_conditions(3, "RLL-S15-C40-R-L", range(200), BOX, 2.0)
    mix = sample_conditions(3, "RLL-S15-C40-R-L", range(200), BOX, 2.0, mixture())
    gnc_part = np.zeros(200, bool)
    for k in CONDITIONS:
        gnc_part |= mix[k] != wide[k]
    assert 0.6 < gnc_part.mean() < 0.8                                   # ~ alpha = 0.7 from the GNC law
    for k in CONDITIONS:
        if k not in ("azimuth", "roll"):                                  # uniform in both components
            np.testing.assert_array_equal(mix[k][~gnc_part], wide[k][~gnc_part], err_msg=k)
    np.testing.assert_array_equal(mix["x_offset"], wide["x_offset"])


def test_mixture_sample_is_a_function_of_seed_case_index():
    full = sample_conditions(9, "RLL-S20-C40-R-L", range(60), BOX, 1.5, mixture())
    part = sample_conditions(9, "RLL-S20-C40-R-L", [41, 7], BOX, 1.5, mixture())
    for k in full:
        assert part[k][0] == full[k][41] and part[k][1] == full[k][7]


def test_mixture_draws_follow_q():
    """Each condition's marginal is alpha F_d,B + (1 - alpha) U_B (Kolmogorov-Smirnov)."""
    s = draws(mixture(), 6000, 1)
    for k in CONDITIONS:
        lo, hi = BOX[k]
        d = TABLE_6_1[k]
        m = d.cdf(hi) - d.cdf(lo)

        def cdf(x, d=d, lo=lo, hi=hi, m=m):
            return 0.7 * (d.cdf(x) - d.cdf(lo)) / m + 0.3 * (x - lo) / (hi - lo)

        assert lo <= s[k].min() and s[k].max() <= hi
        assert stats.kstest(s[k], cdf).pvalue > 1e-3, k


def test_default_box_leaves_negligible_gnc_mass_outside():
    assert outside_mass(TABLE_6_1, BOX) == pytest.approx(6.05e-5, rel=0.01)
    assert outside_mass(TABLE_6_1, BOX) < 1e-4
    assert outside_mass(TABLE_6_1, SHELL_BOX) == pytest.approx(0.0081, abs=1e-4)     # Table 6-1's own box
    assert ranges_si(SamplingConfig().ranges) == BOX
    assert ranges_si(SamplingConfig(proposal="shell").ranges) == SHELL_BOX


def _shell_ess_fraction(box):
    """Analytic ESS/N of the shell: 1 / E_q[w^2] = 1 / (|B| prod_k int p_k^2) (separable)."""
    prod = 1.0
    for k in CONDITIONS:
        lo, hi = box[k]
        d = TABLE_6_1[k]
        m = d.cdf(hi) - d.cdf(lo)
        prod *= (hi - lo) * integrate.quad(lambda x: (d.pdf(x) / m) ** 2, lo, hi, limit=200)[0]
    return 1.0 / prod


def _mixture_ess_fraction(proposal, n=400_000):
    """ESS/N of q when p is the design law: 1 / E_q[w^2] = 1 / E_p[p / q], MC over draws of p."""
    rng = np.random.default_rng(7)
    x = {}
    for k in CONDITIONS:
        lo, hi = proposal.ranges[k]
        d = TABLE_6_1[k]
        x[k] = d.ppf(rng.uniform(d.cdf(lo), d.cdf(hi), n))
    return 1.0 / float(np.mean(sample_weights(x, TABLE_6_1, proposal.ranges, proposal)))


@pytest.mark.parametrize("proposal, expected", [
    (Proposal("shell", SHELL_BOX), 0.102),                    # issue 22: ESS 30.5 of 300
    (mixture(0.5, SHELL_BOX), 0.627),
    (Proposal("shell", BOX), 0.031),
    (mixture(0.6), 0.650),
    (mixture(0.7), 0.742),                                    # the default
    (Proposal("gnc", BOX, 1.0, GncConfig()), 1.0),
])
def test_ess_fraction_of_each_proposal(proposal, expected):
    """Kish ESS / N of 20,000 draws of q agrees with the analytic (shell) / MC (mixture) value."""
    theory = _shell_ess_fraction(proposal.ranges) if proposal.kind == "shell" else _mixture_ess_fraction(proposal)
    assert theory == pytest.approx(expected, abs=0.003)
    x = draws(proposal, 20_000, 3)
    w = sample_weights(x, TABLE_6_1, proposal.ranges, proposal)
    assert kish_ess(w) / w.size == pytest.approx(theory, rel=0.06)
    # w = p / q has mean 1 under q (5 standard errors sqrt(Var_q w / n), Var_q w = 1 / (ESS/N) - 1)
    assert np.mean(w) == pytest.approx(1.0, abs=5 * math.sqrt((1 / theory - 1) / w.size) + 1e-9)


def test_w_max_is_the_supremum_of_p_over_q():
    # shell: |B| times the peak of p (the Gaussian peaks and the Rayleigh mode over the uniform density)
    peak = 1.0
    for k in CONDITIONS:
        lo, hi = SHELL_BOX[k]
        d = TABLE_6_1[k]
        mode = (1.0 / 3.0) if k == "v_horizontal" else d.mean()
        peak *= (hi - lo) * d.pdf(mode) / (d.cdf(hi) - d.cdf(lo))
    shell = Proposal("shell", SHELL_BOX)
    assert max_weight(TABLE_6_1, shell) == pytest.approx(peak, rel=1e-9)
    assert peak == pytest.approx(37.74, abs=0.01)
    # mixture with p = its design law: p_peak / (alpha p_peak + (1 - alpha) u) < 1 / alpha
    mix = mixture()
    u = 1.0 / mix.volume()
    p_peak = max_weight(TABLE_6_1, Proposal("shell", BOX)) * u
    assert max_weight(TABLE_6_1, mix) == pytest.approx(p_peak / (0.7 * p_peak + 0.3 * u), rel=1e-9)
    assert max_weight(TABLE_6_1, mix) == pytest.approx(1.424, abs=1e-3)
    assert max_weight(TABLE_6_1, mix) < 1 / 0.7
    # a changed law p': w_max bounds every sampled weight and stays within the defence p'_max / ((1 - alpha) u)
    changed = gnc_distributions(CHANGED)
    w_max = max_weight(changed, mix)
    x = draws(mix, 50_000, 5)
    w = sample_weights(x, changed, BOX, mix)
    defence = max_weight(changed, Proposal("shell", BOX)) / 0.3
    assert w.max() <= w_max <= defence
    assert w.max() > 0.5 * w_max                                      # and is not a loose bound here


def _synthetic_failure(c):
    """A cheap stand-in for a touchdown's failure (hard, fast, tilted): no simulation."""
    return (0.55 * c["v_vertical"] + 0.5 * c["v_horizontal"] * (1 + np.cos(c["azimuth"] - c["roll"]))
            + 5.0 * np.abs(c["pitch"] + c["yaw"])) > 1.6


def test_reweighted_mixture_agrees_with_a_fresh_campaign_of_the_changed_law():
    """Item 1: a mixture campaign (Table 6-1 design law) re-weighted to a changed gnc: law gives
    the failure probability of a campaign drawn from that law, within Monte Carlo error."""
    n = 8000
    mix = mixture()
    x = draws(mix, n, 11)
    changed = gnc_distributions(CHANGED)
    reweighted = exceedance_probability(_synthetic_failure(x).astype(float), sample_weights(x, changed, BOX, mix),
                                        limit=0.5, side="above")
    fresh_q = Proposal("gnc", BOX, 1.0, CHANGED)
    y = draws(fresh_q, n, 12)
    w = sample_weights(y, changed, BOX, fresh_q)
    assert w == pytest.approx(np.ones(n), rel=1e-9)                   # p' / q = 1: the law's own draws
    fresh = exceedance_probability(_synthetic_failure(y).astype(float), None, limit=0.5, side="above")
    assert 0.05 < fresh.estimate < 0.5
    se = math.sqrt(reweighted.estimate * (1 - reweighted.estimate) / reweighted.n_star
                   + fresh.estimate * (1 - fresh.estimate) / n)
    assert abs(reweighted.estimate - fresh.estimate) < 4 * se
    # and the Table 6-1 answer differs from it by many standard errors (the re-weighting does something)
    base = exceedance_probability(_synthetic_failure(x).astype(float), sample_weights(x, TABLE_6_1, BOX, mix),
                                  limit=0.5, side="above")
    assert abs(base.estimate - fresh.estimate) > 10 * se


def test_the_campaign_stores_q_and_the_weights_read_it_back():
    mix = mixture(0.6)
    idx = list(range(40))
    cond = sample_conditions(2, "RLL-S10-F-R-L", idx, BOX, 0.0, mix)
    ds = run_shard(cond, idx, lambda c: SampleResult("stable", "", {"primary_stroke": 0.1}),
                   {"primary_stroke": ("m", "s_ps")})
    ds = aggregate_shards([ds], 40, BOX, mix)
    assert ds.attrs["sampling_proposal"] == "mixture" and ds.attrs["sampling_alpha"] == 0.6
    assert Proposal.from_attrs(ds.attrs, BOX) == mix
    s = case_sampling(ds)                                              # gnc = Table 6-1
    np.testing.assert_allclose(s.weights, sample_weights(cond, TABLE_6_1, BOX, mix), rtol=1e-12)
    assert s.proposal.alpha == 0.6 and s.w_max == pytest.approx(max_weight(TABLE_6_1, mix))
    # a campaign file without the attributes was drawn from the shell (files written before the proposal)
    for key in ("sampling_proposal", "sampling_alpha", "sampling_design_gnc"):
        del ds.attrs[key]
    assert case_sampling(ds).proposal.kind == "shell"
    ds.attrs.update(sampling_proposal="mixture")
    with pytest.raises(ValueError, match="sampling_alpha"):
        case_sampling(ds)


def test_bad_proposal_settings_are_named():
    with pytest.raises(ValueError, match="alpha"):
        SamplingConfig(alpha=1.0)
    with pytest.raises(ValueError, match="proposal"):
        SamplingConfig(proposal="uniform")
    with pytest.raises(ValueError, match="box differs"):
        sample_conditions(1, "X", [0], BOX, 0.0, Proposal("shell", SHELL_BOX))
    narrow = GncConfig(v_vertical={"distribution": "normal", "mean": 10.0, "three_sigma": 0.3})
    with pytest.raises(ValueError, match="design_gnc.v_vertical"):
        sample_conditions(1, "X", range(20), BOX, 0.0, Proposal("mixture", BOX, 0.7, narrow))
