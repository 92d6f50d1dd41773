"""Per-case failure statistics (thesis 6.3.1): one sampling series -> P_fail per failure mode.

For each failure mode the limit-of-function exceedance of its measure (eq. 6.1) is estimated
with the importance weights p / q (eq. 6.8, 6.17; q the campaign's proposal) and bounded (eq.
6.10 as read by SPEC-INDEX: ``landsafe.stats.exceedance``); the marginal distribution of every
measure is identified (6.3.1). Failure modes (thesis 3.4, 6.2.2):

==========================  ========================  =====================================
mode                        measure                   failure when
==========================  ========================  =====================================
instability                 stability_distance        d_stab <= 0 (eq. 6.12)
ground_contact              ground_clearance          d_gc <= 0 (eq. 6.13)
primary_stroke              primary_stroke            s_ps >= primary stroke limit (6.14)
secondary_tension           secondary_tension         |s_ss,tension| >= tension limit (6.15)
secondary_compression       secondary_compression     s_ss,compression >= limit (6.16)
==========================  ========================  =====================================

Failed simulations (status ``failed``) have no trusted measures: they are counted as
exceeding every limit or excluded (``statistics.failed_runs``), and always counted.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import xarray as xr

from landsafe.schema import typed
from landsafe.stats.config import GncConfig, StatisticsConfig
from landsafe.stats.distribution_identification import identify_distribution
from landsafe.campaigns.aggregate import status_counts
from landsafe.campaigns.proposal import Proposal
from landsafe.campaigns.shards import STATUS_FLAGS
from landsafe.stats.exceedance import event_bound, kish_ess
from landsafe.stats.weights import CONDITIONS, gnc_distributions, max_weight, sample_weights, sampled_mass

__all__ = ["FAILURE_MODES", "JOINT", "MEASURE_SUPPORT", "SLOPE_MODES", "CaseSampling", "case_sampling", "case_weights",
           "joint_indicator", "mode_indicators", "case_statistics", "lander_limits"]

log = logging.getLogger("landsafe.stats.case_statistics")

#: The modes whose failure model is a curve of the slope (8.2.1, 8.2.2), measured on the same
#: touchdowns, so their union is counted per touchdown; ground contact is modelled from the flat
#: case's clearance and the roughness (8.2.3), not from these touchdowns.
SLOPE_MODES = ("instability", "primary_stroke", "secondary_compression", "secondary_tension")
#: Key of the joint indicator ("any of SLOPE_MODES failed").
JOINT = "any"

#: mode -> (measure, side of the limit that fails)
FAILURE_MODES = {
    "instability": ("stability_distance", "below"),
    "ground_contact": ("ground_clearance", "below"),
    "primary_stroke": ("primary_stroke", "above"),
    "secondary_tension": ("secondary_tension", "above"),
    "secondary_compression": ("secondary_compression", "above"),
}
#: physical domain of each measure, for the domain check of 6.3.1
MEASURE_SUPPORT = {"stability_distance": "real", "ground_clearance": "real", "primary_stroke": "positive",
                   "secondary_tension": "positive", "secondary_compression": "positive"}


def lander_limits(spec) -> dict[str, float]:
    """Limits of function per mode (m): 0 for stability and clearance, the stroke limits of the spec."""
    return {"instability": 0.0, "ground_contact": 0.0,
            "primary_stroke": float(spec.limits.primary_stroke),
            "secondary_tension": float(spec.limits.secondary_tension),
            "secondary_compression": float(spec.limits.secondary_compression)}


def _sampled_ranges(ds: xr.Dataset) -> dict[str, tuple[float, float]]:
    out = {}
    for k in CONDITIONS:
        attrs = ds[k].attrs
        if "sampled_lower" not in attrs or "sampled_upper" not in attrs:
            raise ValueError(f"campaign variable {k!r} has no sampled_lower/sampled_upper attributes")
        out[k] = (float(attrs["sampled_lower"]), float(attrs["sampled_upper"]))
    return out


@dataclass(frozen=True)
class CaseSampling:
    """The weights of a campaign under a GNC law, with what its bounds need (SPEC-INDEX 6.2, 6.10)."""

    weights: np.ndarray
    """w_i = p(x_i) / q(x_i) per touchdown (eq. 6.8; p from ``gnc``, q from the campaign's proposal)."""
    w_max: float
    """sup over the box of p / q (``weights.max_weight``), the zero-failure bound's factor."""
    outside_mass: float
    """GNC mass outside the sampling box, added to every upper bound."""
    mass: dict
    """GNC mass inside the box per condition and ``total`` (``weights.sampled_mass``)."""
    proposal: Proposal

    def record(self) -> dict:
        """The JSON fields of the case statistics that describe the sampling."""
        return {"proposal": self.proposal.kind, "alpha": self.proposal.alpha, "w_max": self.w_max,
                "gnc_mass_outside_box": self.outside_mass, "ess": kish_ess(self.weights),
                "largest_sampled_weight": float(self.weights.max() / self.weights.mean()) if self.weights.size else 0.0}


def case_sampling(ds: xr.Dataset, gnc: GncConfig | Mapping | None = None) -> CaseSampling:
    """Weights p / q of a campaign's touchdowns under the GNC law ``gnc`` (default Table 6-1).

    q is the proposal stored in the campaign (``landsafe.campaigns.proposal.Proposal.from_attrs``;
    a campaign without one was drawn from the shell), never the current ``sampling:`` config.
    """
    dists = gnc_distributions(gnc)
    ranges = _sampled_ranges(ds)
    proposal = Proposal.from_attrs(ds.attrs, ranges)
    cond = {k: ds[k].values for k in CONDITIONS}
    mass = sampled_mass(dists, ranges)
    return CaseSampling(sample_weights(cond, dists, ranges, proposal), max_weight(dists, proposal),
                        float(max(0.0, 1.0 - mass["total"])), mass, proposal)


def case_weights(ds: xr.Dataset, gnc: GncConfig | Mapping | None = None) -> tuple[np.ndarray, dict]:
    """Eq. 6.8 weights p / q of a campaign's samples and the GNC mass inside the sampled ranges."""
    s = case_sampling(ds, gnc)
    return s.weights, s.mass


def mode_indicators(ds: xr.Dataset, limits: Mapping[str, float],
                    failed_runs: str = "count_as_failure") -> dict[str, np.ndarray]:
    """Per measured mode, 1_i per touchdown: 1.0 beyond the limit, 0.0 within, NaN left out.

    A failed run (or a NaN measure) is 1.0 with ``failed_runs="count_as_failure"`` and NaN (not
    part of the mode's sample) with ``"exclude"``. Modes whose measure the campaign lacks are absent.
    """
    if failed_runs not in ("count_as_failure", "exclude"):
        raise ValueError(f"statistics.failed_runs must be count_as_failure or exclude, got {failed_runs!r}")
    failed = ds["status"].values == STATUS_FLAGS["failed"]
    out = {}
    for mode, (measure, side) in FAILURE_MODES.items():
        if measure not in ds:
            continue
        y = np.where(failed, np.nan, ds[measure].values.astype(float))
        missing = np.isnan(y)
        with np.errstate(invalid="ignore"):
            beyond = (y <= float(limits[mode])) if side == "below" else (y >= float(limits[mode]))
        out[mode] = np.where(missing, 1.0 if failed_runs == "count_as_failure" else np.nan, beyond.astype(float))
    return out


def case_statistics(ds: xr.Dataset, limits: Mapping[str, float], gnc: GncConfig | Mapping | None = None,
                    settings: StatisticsConfig | Mapping | None = None) -> dict:
    """The per-case statistics record (``results/statistics/{case}.json``)."""
    settings = typed(settings, StatisticsConfig)
    sampling = case_sampling(ds, gnc)
    weights = sampling.weights
    failed = ds["status"].values == STATUS_FLAGS["failed"]
    if sampling.outside_mass > settings.max_untested_mass:
        log.warning("GNC mass outside the sampled ranges is %.3g (> %.3g): it is added to every upper bound",
                    sampling.outside_mass, settings.max_untested_mass)
    indicators = mode_indicators(ds, limits, settings.failed_runs)
    modes, distributions = {}, {}
    for mode, (measure, side) in FAILURE_MODES.items():
        if mode not in indicators:
            modes[mode] = {"measure": measure, "status": "not_measured"}
            continue
        ind = indicators[mode]
        keep = ~np.isnan(ind)
        values = np.where(failed, np.nan, ds[measure].values.astype(float))
        exc = event_bound(ind[keep] > 0, weights[keep], settings.confidence, sampling.w_max, sampling.outside_mass,
                          settings.bound_sample_size, n_missing=int(np.isnan(values).sum()),
                          limit=float(limits[mode]), side=side)
        modes[mode] = {"measure": measure, "units": ds[measure].attrs.get("units", ""), "status": "ok",
                       **exc.to_dict()}
        distributions[measure] = identify_distribution(values, weights, support=MEASURE_SUPPORT[measure]).to_dict()
    joint = _joint(indicators, modes, sampling, failed, settings)
    return {
        "case": ds.attrs.get("case_id", ""),
        "n_samples": int(ds.sizes["sample"]),
        "status_counts": status_counts(ds),
        "failed_runs": settings.failed_runs,
        **sampling.record(),
        "gnc_mass_in_sampled_range": sampling.mass,
        "confidence": settings.confidence,
        "bound_sample_size": settings.bound_sample_size,
        "modes": modes,
        "joint": joint,
        "distributions": distributions,
    }


def joint_indicator(indicators: Mapping[str, np.ndarray]) -> np.ndarray | None:
    """1_any per touchdown: any of :data:`SLOPE_MODES` failed (the per-touchdown maximum of
    :func:`mode_indicators`; NaN where a run is left out); None if no slope mode was measured."""
    used = [indicators[m] for m in SLOPE_MODES if m in indicators]
    return np.fmax.reduce(used) if used else None


def _joint(indicators, modes, sampling: CaseSampling, failed, settings) -> dict:
    """"Any slope-mode failure" counted per touchdown, with the same estimate and bound as a mode,
    and beside it the product rule 1 - prod(1 - P_m) of the same modes (docs/statistics.md, "Composite")."""
    joint = joint_indicator(indicators)
    if joint is None:
        return {"status": "not_measured"}
    keep = ~np.isnan(joint)
    exc = event_bound(joint[keep] > 0, sampling.weights[keep], settings.confidence, sampling.w_max,
                      sampling.outside_mass, settings.bound_sample_size, n_missing=int(failed.sum()), limit=1.0,
                      side="above")
    used = [m for m in SLOPE_MODES if m in indicators]
    product = 1.0 - float(np.prod([1.0 - modes[m]["estimate"] for m in used]))
    return {"status": "ok", "modes": used, "product_of_modes": product, **exc.to_dict()}
