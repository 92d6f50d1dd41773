"""Per-case failure statistics (thesis 6.3.1): one sampling series -> P_fail per failure mode.

For each failure mode the limit-of-function exceedance of its measure (eq. 6.1) is estimated
with the GNC weights (eq. 6.17) and bounded (eq. 6.10); the marginal distribution of every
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

import numpy as np
import xarray as xr

from landsafe.schema import typed
from landsafe.stats.config import GncConfig, StatisticsConfig
from landsafe.stats.distribution_identification import identify_distribution
from landsafe.campaigns.aggregate import status_counts
from landsafe.campaigns.shards import STATUS_FLAGS
from landsafe.stats.exceedance import exceedance_probability, kish_ess
from landsafe.stats.weights import CONDITIONS, gnc_distributions, sample_weights, sampled_mass

__all__ = ["FAILURE_MODES", "MEASURE_SUPPORT", "case_weights", "case_statistics", "lander_limits"]

log = logging.getLogger("landsafe.stats.case_statistics")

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


def case_weights(ds: xr.Dataset, gnc: GncConfig | Mapping | None = None) -> tuple[np.ndarray, dict]:
    """Eq. 6.17 weights of a campaign's samples and the GNC mass inside the sampled ranges."""
    dists = gnc_distributions(gnc)
    ranges = _sampled_ranges(ds)
    cond = {k: ds[k].values for k in CONDITIONS}
    return sample_weights(cond, dists, ranges), sampled_mass(dists, ranges)


def case_statistics(ds: xr.Dataset, limits: Mapping[str, float], gnc: GncConfig | Mapping | None = None,
                    settings: StatisticsConfig | Mapping | None = None) -> dict:
    """The per-case statistics record (``results/statistics/{case}.json``)."""
    settings = typed(settings, StatisticsConfig)
    weights, mass = case_weights(ds, gnc)
    status = ds["status"].values
    failed = status == STATUS_FLAGS["failed"]
    untested = 1.0 - mass["total"]
    if untested > settings.max_untested_mass:
        log.warning("GNC mass outside the sampled ranges is %.3g (> %.3g): the estimates hold for the GNC law "
                    "truncated to the sampled box only", untested, settings.max_untested_mass)
    missing = "exceeded" if settings.failed_runs == "count_as_failure" else "omit"
    modes, distributions = {}, {}
    for mode, (measure, side) in FAILURE_MODES.items():
        if measure not in ds:
            modes[mode] = {"measure": measure, "status": "not_measured"}
            continue
        values = np.where(failed, np.nan, ds[measure].values.astype(float))
        exc = exceedance_probability(values, weights, limit=float(limits[mode]), side=side,
                                     confidence=settings.confidence, missing=missing,
                                     sample_size=settings.bound_sample_size)
        modes[mode] = {"measure": measure, "units": ds[measure].attrs.get("units", ""), "status": "ok",
                       **exc.to_dict()}
        distributions[measure] = identify_distribution(values, weights, support=MEASURE_SUPPORT[measure]).to_dict()
    joint = _joint(ds, modes, weights, failed, missing, settings)
    return {
        "case": ds.attrs.get("case_id", ""),
        "n_samples": int(ds.sizes["sample"]),
        "status_counts": status_counts(ds),
        "failed_runs": settings.failed_runs,
        "ess": kish_ess(weights),
        "gnc_mass_in_sampled_range": mass,
        "confidence": settings.confidence,
        "modes": modes,
        "joint": joint,
        "distributions": distributions,
    }


def _joint(ds, modes, weights, failed, missing, settings) -> dict:
    """"Any slope-mode failure" counted per touchdown (``landsafe.stats.touchdown_failures``), with the
    same estimate and bound as a mode, and beside it the product rule 1 - prod(1 - P_m) of the same modes."""
    from landsafe.stats.touchdown_failures import JOINT, SLOPE_MODES, touchdown_failures

    indicators, kept = touchdown_failures(ds, {"modes": modes}, settings.failed_runs)
    if JOINT not in indicators:
        return {"status": "not_measured"}
    values = np.full(failed.shape, np.nan)
    values[kept] = indicators[JOINT].astype(float)
    values[failed] = np.nan  # a failed run is handled by ``missing`` exactly as in every mode
    exc = exceedance_probability(values, weights, limit=1.0, side="above", confidence=settings.confidence,
                                 missing=missing, sample_size=settings.bound_sample_size)
    used = [m for m in SLOPE_MODES if m in indicators]
    product = 1.0 - float(np.prod([1.0 - modes[m]["estimate"] for m in used]))
    return {"status": "ok", "modes": used, "product_of_modes": product, **exc.to_dict()}
