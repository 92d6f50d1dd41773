"""The GNC touchdown law of Table 6-1 as frozen distributions, cut to a sampled box (eq. 6.17).

One place for the densities that both sides of an importance weight need: p, the post-processing
``gnc:`` law of :mod:`landsafe.stats.weights`, and the design law inside the sampling proposal
(:mod:`landsafe.campaigns.proposal`). Conditions are in SI (m s-1, rad); the config gives angles
in deg.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from scipy import stats

from landsafe.campaigns.sampling import CONDITIONS
from landsafe.schema import typed
from landsafe.stats.config import GncConfig

__all__ = ["ANGLES", "gnc_distributions", "sampled_range", "sampled_mass", "outside_mass", "condition_weights",
           "gnc_density"]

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


def sampled_range(ranges: Mapping[str, tuple[float, float]], name: str) -> tuple[float, float]:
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
        lo, hi = sampled_range(ranges, name)
        mass[name] = float(dist.cdf(hi) - dist.cdf(lo))
    mass["total"] = float(np.prod(list(mass.values())))
    return mass


def condition_weights(values, distribution, box: tuple[float, float]) -> np.ndarray:
    """Eq. 6.8 for one condition: the GNC density truncated to the sampled range, at ``values``."""
    x = np.asarray(values, dtype=float)
    lo, hi = box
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
        w = condition_weights(conditions[name], dist, sampled_range(ranges, name))
        dens = w if dens is None else dens * w
    if dens is None:
        raise ValueError("no GNC distributions given")
    return dens


def outside_mass(distributions: Mapping, ranges: Mapping[str, tuple[float, float]]) -> float:
    """GNC probability mass outside the box, 1 - prod_k P(a_lb,k <= X_k <= a_ub,k)."""
    return float(max(0.0, 1.0 - sampled_mass(distributions, ranges)["total"]))
