"""The sampling proposal q of the touchdown conditions (SPEC-INDEX "6.2 sampling"; thesis 6.2.1).

Three proposals over the sampling box B = prod_k [a_lb,k, a_ub,k] (``sampling.ranges``):

- ``shell`` (thesis 6.2.1): q(x) = u = 1 / |B|, every condition uniform over its range;
- ``gnc``: q(x) = d_B(x) = prod_k d_k(x_k) / D_k, the design GNC law ``sampling.design_gnc``
  (default Table 6-1) cut to the box (D_k = its mass inside [a_lb,k, a_ub,k]);
- ``mixture`` (default): q(x) = alpha d_B(x) + (1 - alpha) u, a defensive mixture (Hesterberg
  1995): the GNC component puts the touchdowns where the GNC law has its mass, the uniform one
  keeps every point of the box covered, so p / q <= p / ((1 - alpha) u) for any law p.

A sample is drawn from the uniform numbers of its own generator (``sampling.sample_generator``):
u_1..u_6 for the conditions and, for the mixture, u_9 (after the two position numbers) for the
component, GNC if u_9 < alpha. The uniform component maps u_k to a_lb + (a_ub - a_lb) u_k (the
shell's draw, bit for bit), the GNC component to the inverse CDF of the cut law,
F_k^-1(F_k(a_lb) + u_k D_k). Each sample is a function of (seed, case, i) only.

The proposal's parameters are stored with the campaign (:meth:`Proposal.attrs`), so the weights
p / q of eq. 6.8 read q from the campaign, never from the current config.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from landsafe.campaigns.sampling import CONDITIONS
from landsafe.schema import typed
from landsafe.stats.config import GncConfig

__all__ = ["PROPOSALS", "Proposal"]

PROPOSALS = ("mixture", "gnc", "shell")


@dataclass(frozen=True)
class Proposal:
    """A sampling proposal over a box (SI ranges): its kind, mixture weight and design GNC law."""

    kind: str
    ranges: Mapping[str, tuple[float, float]]
    """Sampling box per condition, SI (m s-1, rad)."""
    alpha: float = 0.0
    """Weight of the design-GNC component: the mixture's alpha, 1 for ``gnc``, 0 for ``shell``."""
    design: GncConfig | None = None
    """Design GNC law (config units); None for the shell."""

    def __post_init__(self):
        if self.kind not in PROPOSALS:
            raise ValueError(f"sampling.proposal must be one of {PROPOSALS}, got {self.kind!r}")
        if not 0.0 <= self.alpha <= 1.0:
            raise ValueError(f"sampling.alpha must lie in [0, 1], got {self.alpha!r}")
        if self.alpha > 0 and self.design is None:
            raise ValueError(f"proposal {self.kind!r} needs its design GNC law (sampling.design_gnc)")
        missing = [k for k in CONDITIONS if k not in self.ranges]
        if missing:
            raise KeyError(f"proposal box has no range for {missing}")

    @classmethod
    def from_sampling(cls, sampling, ranges_si: Mapping[str, tuple[float, float]]) -> "Proposal":
        """The proposal of a ``sampling:`` section (SamplingConfig or its dict) on the SI box ``ranges_si``."""
        from landsafe.campaigns.config import SamplingConfig
        cfg = typed(sampling, SamplingConfig)
        alpha = {"shell": 0.0, "gnc": 1.0, "mixture": float(cfg.alpha)}[cfg.proposal]
        return cls(cfg.proposal, dict(ranges_si), alpha, cfg.design_gnc if alpha > 0 else None)

    # --- campaign attributes -------------------------------------------------------------------
    def attrs(self) -> dict:
        """netCDF global attributes that define q (the box is on the condition variables)."""
        return {"sampling_proposal": self.kind, "sampling_alpha": float(self.alpha),
                "sampling_design_gnc": json.dumps(self.design.model_dump() if self.design else None, sort_keys=True),
                "sampling_design_gnc_units": "m s-1 (velocities), deg (angles)"}

    @classmethod
    def from_attrs(cls, attrs: Mapping, ranges_si: Mapping[str, tuple[float, float]]) -> "Proposal":
        """The proposal a campaign was drawn from; campaigns without ``sampling_proposal`` were drawn
        from the shell (every campaign written before the proposal existed)."""
        kind = str(attrs.get("sampling_proposal", "shell"))
        if kind == "shell":
            return cls("shell", dict(ranges_si))
        if "sampling_alpha" not in attrs or "sampling_design_gnc" not in attrs:
            raise ValueError(f"campaign drawn from proposal {kind!r} lacks sampling_alpha / sampling_design_gnc "
                             "attributes: q cannot be computed, rebuild the campaign file")
        design = json.loads(attrs["sampling_design_gnc"])
        return cls(kind, dict(ranges_si), float(attrs["sampling_alpha"]), GncConfig(**design))

    # --- law ----------------------------------------------------------------------------------
    def _design(self) -> dict:
        from landsafe.stats.weights import gnc_distributions
        return gnc_distributions(self.design)

    def volume(self) -> float:
        """|B| in SI units (m2 s-2 rad4): the uniform density is 1 / |B|."""
        return float(np.prod([hi - lo for lo, hi in (self.ranges[k] for k in CONDITIONS)]))

    def draw(self, uniforms: np.ndarray, component: np.ndarray) -> dict[str, np.ndarray]:
        """Conditions (SI) from uniforms (n x 6, order CONDITIONS) and component numbers (n,) in [0, 1).

        A sample takes the GNC component when its component number is < alpha (never for the shell).
        """
        u = np.asarray(uniforms, dtype=float)
        gnc = np.asarray(component, dtype=float) < self.alpha
        out = {}
        dists = self._design() if gnc.any() else {}
        for k, name in enumerate(CONDITIONS):
            lo, hi = self.ranges[name]
            x = lo + (hi - lo) * u[:, k]
            if gnc.any():
                d = dists[name]
                flo, fhi = d.cdf(lo), d.cdf(hi)
                if not fhi > flo:
                    raise ValueError(f"sampling.design_gnc.{name} has no mass inside the sampling box [{lo}, {hi}]")
                x = np.where(gnc, np.clip(d.ppf(flo + u[:, k] * (fhi - flo)), lo, hi), x)
            out[name] = x
        return out

    def design_density(self, conditions: Mapping[str, np.ndarray]) -> np.ndarray:
        """d_B(x): the design GNC law cut to the box (product of truncated marginals, eq. 6.17 form)."""
        from landsafe.stats.weights import condition_weights
        dens = None
        for name, d in self._design().items():
            w = condition_weights(conditions[name], d, self.ranges[name])
            dens = w if dens is None else dens * w
        return dens

    def density(self, conditions: Mapping[str, np.ndarray]) -> np.ndarray:
        """q(x) at the samples (SI): alpha d_B(x) + (1 - alpha) / |B| inside the box, 0 outside."""
        x = {k: np.asarray(conditions[k], dtype=float) for k in CONDITIONS}
        inside = np.ones(x[CONDITIONS[0]].shape, bool)
        for k in CONDITIONS:
            lo, hi = self.ranges[k]
            inside &= (x[k] >= lo) & (x[k] <= hi)
        q = np.where(inside, (1.0 - self.alpha) / self.volume(), 0.0)
        if self.alpha > 0:
            q = q + self.alpha * self.design_density(x)
        return q
