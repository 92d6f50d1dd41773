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

from landsafe.campaigns.proposal import Proposal
from landsafe.campaigns.sampling import CONDITIONS
from landsafe.stats.gnc_law import (ANGLES, condition_weights, gnc_density, gnc_distributions, outside_mass,
                                    sampled_mass, sampled_range)

__all__ = ["CONDITIONS", "ANGLES", "gnc_distributions", "sampled_mass", "outside_mass", "condition_weights",
           "gnc_density", "sample_weights", "max_weight"]


def _shell(ranges: Mapping[str, tuple[float, float]]):
    return Proposal("shell", {k: sampled_range(ranges, k) for k in CONDITIONS})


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
