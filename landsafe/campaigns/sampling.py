"""Drawing the touchdown conditions (thesis 6.2, Fig. 6-5; initial conditions 6.2.1, Table 6-1).

Sample i of case c is a pure function of (seed, c, i): its generator is seeded with
``SeedSequence([seed, stable_hash(c), i])``, so a sample does not depend on which shard, job or
core produced it. The generator gives 8 uniforms (6 conditions, 2 position numbers) and, for a
mixture proposal, a 9th that picks the sample's component (``landsafe.campaigns.proposal``).
With the thesis's shell every condition is U(a_lb, a_ub) over its range (Table 6-1), the same
numbers bit for bit as before the proposal existed.

For boulder and crater cases the touchdown position (of the lander centre, relative to the
feature centre) is dispersed too (6.4, Fig. 6-17): uniformly over the disc of the feature's
zone of influence, radius = feature radius of influence + footprint radius
(``feature.zone_of_influence(spec.footprint_diameter)``, Fig. 6-17 / 7-7), so every contact
configuration from "footpad on the feature" to "no interference" is probed in proportion
to its area. Flat cases keep the position at the origin and sample k = 6 dimensions, feature
cases k = 8; eq. 6.11 asks n >> 2^k.
"""

from __future__ import annotations

import hashlib
import logging
import math
from collections.abc import Mapping, Sequence

import numpy as np

__all__ = ["CONDITIONS", "OFFSETS", "stable_hash", "ranges_si", "sample_generator", "sample_conditions",
           "n_dimensions", "check_sample_count", "n_shards", "shard_indices"]

log = logging.getLogger("landsafe.campaigns.sampling")

#: Touchdown conditions of Table 6-1 (SI inside: m s-1, rad), in the order they are drawn.
CONDITIONS = ("v_vertical", "v_horizontal", "azimuth", "roll", "pitch", "yaw")
#: Touchdown position of the lander centre relative to the feature centre (m).
OFFSETS = ("x_offset", "y_offset")
_ANGLES = frozenset({"azimuth", "roll", "pitch", "yaw"})


def stable_hash(text: str) -> int:
    """A 64-bit integer of ``text`` that is the same on every machine and Python run (sha256)."""
    return int.from_bytes(hashlib.sha256(text.encode("utf-8")).digest()[:8], "little")


def ranges_si(ranges: Mapping) -> dict[str, tuple[float, float]]:
    """Sampling ranges (config: m s-1, deg) in SI (m s-1, rad)."""
    if hasattr(ranges, "model_dump"):
        ranges = ranges.model_dump()
    out = {}
    for name in CONDITIONS:
        lo, hi = ranges[name]
        scale = math.pi / 180.0 if name in _ANGLES else 1.0
        out[name] = (float(lo) * scale, float(hi) * scale)
    return out


def sample_generator(seed: int, case_id: str, index: int) -> np.random.Generator:
    """The generator of sample ``index`` of ``case_id``: a pure function of its three arguments."""
    if seed < 0 or index < 0:
        raise ValueError(f"seed and sample index must be >= 0 (got seed={seed}, index={index})")
    return np.random.default_rng(np.random.SeedSequence([int(seed), stable_hash(case_id), int(index)]))


def sample_conditions(seed: int, case_id: str, indices: Sequence[int], ranges: Mapping[str, tuple[float, float]],
                      position_radius: float = 0.0, proposal=None) -> dict[str, np.ndarray]:
    """Touchdown conditions (SI) and positions of the samples ``indices`` of a case.

    ``ranges`` in SI (see :func:`ranges_si`); ``position_radius`` (m) > 0 disperses the
    touchdown position uniformly over a disc of that radius (feature cases). ``proposal`` (a
    :class:`landsafe.campaigns.proposal.Proposal` on ``ranges``) draws the conditions from q;
    None is the thesis's shell.
    """
    if position_radius < 0 or not math.isfinite(position_radius):
        raise ValueError(f"position_radius must be a finite length >= 0 m, got {position_radius!r}")
    if proposal is not None and dict(proposal.ranges) != dict(ranges):
        raise ValueError("sample_conditions: the proposal's box differs from the sampling ranges")
    idx = np.asarray(indices, dtype=np.int64)
    mixed = proposal is not None and proposal.alpha > 0
    u = np.empty((idx.size, len(CONDITIONS) + 2))
    component = np.ones(idx.size)  # >= alpha: the uniform component
    for j, i in enumerate(idx):
        # always draw all 8 numbers, so the 6 conditions of sample i are the same with or without a feature
        rng = sample_generator(seed, case_id, int(i))
        u[j] = rng.random(len(CONDITIONS) + 2)
        if mixed:
            component[j] = rng.random()
    if mixed:
        out = proposal.draw(u[:, :len(CONDITIONS)], component)
    else:
        out = {name: ranges[name][0] + (ranges[name][1] - ranges[name][0]) * u[:, k]
               for k, name in enumerate(CONDITIONS)}
    out["x_offset"], out["y_offset"] = np.empty(idx.size), np.empty(idx.size)
    for j in range(idx.size):  # scalar libm calls: the positions stay bit-identical to the shell's record
        radius = position_radius * math.sqrt(u[j, 6])  # uniform in area
        angle = 2.0 * math.pi * u[j, 7] - math.pi
        out["x_offset"][j] = radius * math.cos(angle)
        out["y_offset"][j] = radius * math.sin(angle)
    return out


def n_dimensions(has_feature: bool) -> int:
    """k of eq. 6.11: the six conditions of Table 6-1, plus the position for feature cases."""
    return len(CONDITIONS) + (2 if has_feature else 0)


def check_sample_count(n: int, k: int, factor: float = 4.0, case_id: str = "") -> bool:
    """Eq. 6.11, n >> 2^k read as n >= factor * 2^k; logs a warning and returns False otherwise."""
    need = factor * 2**k
    if n < need:
        log.warning("case %s: n = %d samples for k = %d sampled dimensions; eq. 6.11 asks n >> 2^k = %d "
                    "(read as n >= %g)", case_id or "?", n, k, 2**k, need)
        return False
    return True


def n_shards(n_samples: int, shard_size: int) -> int:
    """Number of shards of a case."""
    if n_samples <= 0 or shard_size <= 0:
        raise ValueError(f"n_samples and shard_size must be > 0 (got {n_samples}, {shard_size})")
    return -(-n_samples // shard_size)


def shard_indices(n_samples: int, shard_size: int, shard: int) -> range:
    """Sample indices of shard ``shard`` (0-based): [shard * size, min(n, (shard + 1) * size))."""
    count = n_shards(n_samples, shard_size)
    if not 0 <= shard < count:
        raise ValueError(f"shard {shard} out of range: the case has {count} shards of {shard_size} samples")
    return range(shard * shard_size, min(n_samples, (shard + 1) * shard_size))
