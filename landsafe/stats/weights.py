"""Sample weights from the GNC dispersions (thesis eq. 6.8, 6.17; Table 6-1 post-processing).

The sampling shell draws every touchdown condition uniformly over its sampled range (6.2.1).
The weight of sample i is the density of the GNC distribution at x_i (eq. 6.8), multiplied
over the six independent conditions (eq. 6.17). Each density is *truncated to the sampled
range* [a_lb, a_ub]: f(x) / (F(a_ub) - F(a_lb)) inside, 0 outside. The constant cancels in the
self-normalised ECDF of eq. 6.9, so the estimates are those of the GNC distribution
conditioned on the sampled box; the GNC mass outside the box is reported by
:func:`sampled_mass` and must stay small for the estimate to stand for the full dispersion.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from scipy import stats

from landsafe.campaigns.sampling import CONDITIONS
from landsafe.schema import typed
from landsafe.stats.config import GncConfig

__all__ = ["CONDITIONS", "ANGLES", "gnc_distributions", "sampled_mass", "condition_weights", "sample_weights"]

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


def sample_weights(conditions: Mapping[str, np.ndarray], distributions: Mapping,
                   ranges: Mapping[str, tuple[float, float]]) -> np.ndarray:
    """Eq. 6.17: w_i = product over the conditions of their truncated GNC densities at sample i.

    ``conditions`` maps every name of ``distributions`` to the sampled values (SI), ``ranges``
    to the sampled (a_lb, a_ub) in SI.
    """
    weights = None
    for name, dist in distributions.items():
        if name not in conditions:
            raise KeyError(f"touchdown condition {name!r} missing from the samples")
        w = condition_weights(conditions[name], dist, _range(ranges, name))
        weights = w if weights is None else weights * w
    if weights is None:
        raise ValueError("no GNC distributions given")
    return weights
