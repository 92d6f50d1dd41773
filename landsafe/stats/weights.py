"""Sample weights p / q from the GNC dispersions and the proposal (thesis eq. 6.8, 6.17; SPEC-INDEX 6.2).

p is the GNC law of the post-processing ``gnc:`` section (Table 6-1) *cut to the sampled box*
B: the product over the six independent conditions (eq. 6.17) of f_k(x) / (F_k(a_ub) - F_k(a_lb))
inside, 0 outside. q is the density the touchdowns were drawn from
(:class:`landsafe.campaigns.proposal.Proposal`; the thesis's shell q = 1 / |B|, where the weights
are eq. 6.17 times the constant |B|, which cancels in the self-normalised ECDF of eq. 6.9).
The weight of sample i is w_i = p(x_i) / q(x_i), whose mean under q is 1.

The estimates are those of the GNC law conditioned on B; its mass outside B (:func:`sampled_mass`,
:func:`outside_mass`) is added to every upper bound (``landsafe.stats.exceedance``).
:func:`max_weight` gives w_max = sup_B p / q, the factor of the zero-failure bound.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from scipy import stats

from landsafe.campaigns.sampling import CONDITIONS
from landsafe.schema import typed
from landsafe.stats.config import GncConfig

__all__ = ["CONDITIONS", "ANGLES", "gnc_distributions", "sampled_mass", "outside_mass", "condition_weights",
           "gnc_density", "sample_weights", "max_weight"]

#: Conditions given in deg at the config edge.
ANGLES = frozenset({"azimuth", "roll", "pitch", "yaw"})


def _frozen(dispersion, scale: float):
    kind = dispersion.distribution
    if kind == "normal":
        return stats.norm(loc=dispersion.mean * scale, scale=dispersion.three_sigma / 3.0 * scale)
    if kind == "rayleigh":
        return stats.rayleigh(loc=0.0, scale=dispersion.three_sigma / 3.0 * scale)
    if kind == "uniform":
        lo, hi = dispersion.lower * scale, dispersion.upper * scale
        return stats.uniform(loc=lo, scale=hi - lo)
    raise ValueError(f"unknown GNC distribution {kind!r}")


def gnc_distributions(gnc: GncConfig | Mapping | None = None) -> dict[str, stats.rv_continuous]:
    """Frozen scipy distributions of the six touchdown conditions, in SI (m s-1, rad)."""
    gnc = typed(gnc, GncConfig)
    return {name: _frozen(getattr(gnc, name), np.pi / 180.0 if name in ANGLES else 1.0) for name in CONDITIONS}


def _range(ranges: Mapping[str, tuple[float, float]], name: str) -> tuple[float, float]:
    try:
        lo, hi = ranges[name]
    except KeyError:
        raise KeyError(f"no sampled range for touchdown condition {name!r}") from None
    if not hi > lo:
        raise ValueError(f"sampled range of {name!r} is empty: [{lo}, {hi}]")
    return float(lo), float(hi)


def sampled_mass(distributions: Mapping, ranges: Mapping[str, tuple[float, float]]) -> dict[str, float]:
    """GNC probability P(a_lb <= X <= a_ub) per condition and, under ``"total"``, their product."""
    mass = {}
    for name, dist in distributions.items():
        lo, hi = _range(ranges, name)
        mass[name] = float(dist.cdf(hi) - dist.cdf(lo))
    mass["total"] = float(np.prod(list(mass.values())))
    return mass


def condition_weights(values, distribution, sampled_range: tuple[float, float]) -> np.ndarray:
    """Eq. 6.8 for one condition: the GNC density truncated to the sampled range, at ``values``."""
    x = np.asarray(values, dtype=float)
    lo, hi = sampled_range
    mass = distribution.cdf(hi) - distribution.cdf(lo)
    if not mass > 0:
        raise ValueError(f"the GNC distribution has no mass inside the sampled range [{lo}, {hi}]")
    inside = (x >= lo) & (x <= hi)
    return np.where(inside, distribution.pdf(x) / mass, 0.0)


def gnc_density(conditions: Mapping[str, np.ndarray], distributions: Mapping,
                ranges: Mapping[str, tuple[float, float]]) -> np.ndarray:
    """Eq. 6.17: p(x_i) = product over the conditions of their truncated GNC densities at sample i.

    ``conditions`` maps every name of ``distributions`` to the sampled values (SI), ``ranges``
    to the sampled (a_lb, a_ub) in SI.
    """
    dens = None
    for name, dist in distributions.items():
        if name not in conditions:
            raise KeyError(f"touchdown condition {name!r} missing from the samples")
        w = condition_weights(conditions[name], dist, _range(ranges, name))
        dens = w if dens is None else dens * w
    if dens is None:
        raise ValueError("no GNC distributions given")
    return dens


def _shell(ranges: Mapping[str, tuple[float, float]]):
    from landsafe.campaigns.proposal import Proposal
    return Proposal("shell", {k: _range(ranges, k) for k in CONDITIONS})


def sample_weights(conditions: Mapping[str, np.ndarray], distributions: Mapping,
                   ranges: Mapping[str, tuple[float, float]], proposal=None) -> np.ndarray:
    """Eq. 6.8 / 6.17 importance weights w_i = p(x_i) / q(x_i) (dimensionless, mean 1 under q).

    p: :func:`gnc_density` on ``ranges``; q: ``proposal``'s density
    (:class:`landsafe.campaigns.proposal.Proposal`), the uniform box of ``ranges`` (the shell)
    when None.
    """
    p = gnc_density(conditions, distributions, ranges)
    q = (proposal or _shell(ranges)).density(conditions)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(p > 0, p / np.where(q > 0, q, np.inf), 0.0)


def outside_mass(distributions: Mapping, ranges: Mapping[str, tuple[float, float]]) -> float:
    """GNC probability mass outside the box, 1 - prod_k P(a_lb,k <= X_k <= a_ub,k)."""
    return float(max(0.0, 1.0 - sampled_mass(distributions, ranges)["total"]))


def _ratio_minimum(num, den, lo: float, hi: float, points: int = 20001) -> float:
    """min over [lo, hi] of num(x) / den(x) where den > 0: dense grid, then a bounded refinement
    around the grid's minimum (the ratios of Table 6-1's families are smooth, log-quadratic)."""
    from scipy import optimize
    x = np.linspace(lo, hi, points)
    d = den(x)
    ok = d > 0
    if not ok.any():
        return np.inf
    r = np.where(ok, num(x) / np.where(ok, d, 1.0), np.inf)
    j = int(np.argmin(r))
    best = float(r[j])
    a, b = x[max(j - 1, 0)], x[min(j + 1, points - 1)]
    if b > a:
        res = optimize.minimize_scalar(lambda t: num(t) / den(t) if den(t) > 0 else np.inf, bounds=(a, b),
                                       method="bounded", options={"xatol": 1e-12 * (hi - lo)})
        best = min(best, float(res.fun))
    return best


def max_weight(distributions: Mapping, proposal) -> float:
    """w_max >= sup over the box of p / q (the zero-failure bound's factor; SPEC-INDEX 6.10).

    With q = alpha d + (1 - alpha) u and p, d, u products over the conditions,

        p / q = 1 / (alpha prod_k d_k/p_k + (1 - alpha) prod_k u_k/p_k)
             <= 1 / (alpha prod_k min d_k/p_k + (1 - alpha) prod_k min u_k/p_k),

    each minimum taken over its condition's range where p_k > 0 (weights are 0 elsewhere). Exact
    for the shell (alpha = 0: |B| times the peak of p) and whenever p is the design law (both
    minima at p's peak); an upper bound otherwise. Returns inf when no bound exists (the ``gnc``
    proposal with a design law narrower than p).
    """
    design = proposal._design() if proposal.alpha > 0 else {}
    prod_u, prod_d = 1.0, 1.0
    for name, p in distributions.items():
        lo, hi = proposal.ranges[name]
        def pk(x, p=p, r=(lo, hi)):
            return condition_weights(x, p, r)

        def uk(x, width=hi - lo):
            return np.full(np.shape(x), 1.0 / width)

        prod_u *= _ratio_minimum(uk, pk, lo, hi)
        if design:
            def dk(x, d=design[name], r=(lo, hi)):
                return condition_weights(x, d, r)

            prod_d *= _ratio_minimum(dk, pk, lo, hi)
    den = proposal.alpha * prod_d + (1.0 - proposal.alpha) * prod_u
    return float(1.0 / den) if den > 0 else float("inf")
