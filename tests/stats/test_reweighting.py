"""Re-weighting uniform samples (eq. 6.17) equals sampling from the GNC distributions directly."""

import numpy as np
import pytest

from landsafe.stats.config import GncConfig
from landsafe.stats.exceedance import exceedance_probability
from landsafe.stats.weights import CONDITIONS, condition_weights, gnc_distributions, sample_weights, sampled_mass

DEG = np.pi / 180
RANGES = {"v_vertical": (1.0, 3.0), "v_horizontal": (0.0, 1.5), "azimuth": (-np.pi, np.pi),
          "roll": (-np.pi, np.pi), "pitch": (-5 * DEG, 5 * DEG), "yaw": (-5 * DEG, 5 * DEG)}


def g(c):
    """A cheap analytic 'stability margin' of the six conditions (fails for hard, fast, tilted)."""
    return (1.0 - 0.35 * c["v_vertical"] - 0.4 * c["v_horizontal"] * (1 + np.cos(c["azimuth"] - c["roll"]))
            - 4.0 * np.abs(c["pitch"] + c["yaw"]))


def truncated_draws(dists, n, rng):
    out = {}
    for name, d in dists.items():
        lo, hi = RANGES[name]
        u = rng.uniform(d.cdf(lo), d.cdf(hi), n)  # inverse-CDF draws of the truncated GNC law
        out[name] = d.ppf(u)
    return out


@pytest.mark.parametrize("gnc", [GncConfig(), GncConfig(pitch={"distribution": "normal", "mean": 0, "three_sigma": 2},
                                                       yaw={"distribution": "normal", "mean": 0, "three_sigma": 2})])
def test_reweighting_equals_resampling(gnc):
    dists = gnc_distributions(gnc)
    rng = np.random.default_rng(2026)
    n = 6000
    uniform = {k: rng.uniform(*RANGES[k], n) for k in CONDITIONS}
    weighted = exceedance_probability(g(uniform), sample_weights(uniform, dists, RANGES), limit=0.0, side="below")
    direct = exceedance_probability(g(truncated_draws(dists, n, rng)), None, limit=0.0, side="below")
    se = np.sqrt(weighted.estimate * (1 - weighted.estimate) / weighted.ess
                 + direct.estimate * (1 - direct.estimate) / direct.n)
    assert 0.02 < direct.estimate < 0.5
    assert abs(weighted.estimate - direct.estimate) < 3 * se
    # the GNC law differs from the uniform sampling: the unweighted fraction is far off
    assert abs(weighted.unweighted_estimate - direct.estimate) > 3 * se


def test_truncated_densities_and_sampled_mass():
    dists = gnc_distributions(GncConfig())
    for name, d in dists.items():
        lo, hi = RANGES[name]
        x = np.linspace(lo, hi, 20001)
        w = condition_weights(x, d, (lo, hi))
        assert np.trapezoid(w, x) == pytest.approx(1.0, rel=1e-6)  # truncated density integrates to 1
        assert condition_weights([lo - 1e-3, hi + 1e-3], d, (lo, hi)).tolist() == [0.0, 0.0]
    mass = sampled_mass(dists, RANGES)
    # Table 6-1: v_v and both tilts at +-3 sigma (0.9973 each), v_h at 4.5 sigma, angles complete
    assert mass["v_vertical"] == pytest.approx(0.9973, abs=1e-4)
    assert mass["azimuth"] == pytest.approx(1.0)
    assert mass["total"] == pytest.approx(0.9973**3 * (1 - np.exp(-0.5 * 4.5**2)), rel=1e-4)
    with pytest.raises(KeyError, match="pitch"):
        sample_weights({k: np.zeros(1) for k in CONDITIONS if k != "pitch"}, dists, RANGES)


def test_gnc_config_rejects_bad_values():
    from pydantic import ValidationError
    with pytest.raises(ValidationError):
        GncConfig(v_vertical={"distribution": "normal", "mean": 2.0, "three_sigma": -1})
    with pytest.raises(ValidationError):
        GncConfig(v_horizontal={"distribution": "rayleigh", "mean": 1.0})
