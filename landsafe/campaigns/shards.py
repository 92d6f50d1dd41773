"""One shard of a sampling series: run the touchdown simulator on each of its samples (Fig. 6-5).

The simulator is injected (``simulate(conditions) -> SampleResult``), so the shell is tested
with cheap analytic functions and run with ``landsafe.touchdown.simulate_touchdown``
(:func:`touchdown_simulator`). A sample whose simulation raises is kept, with status
``failed``, its reason and NaN measures: a shard never crashes on one bad sample and never
drops a row.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from landsafe.campaigns.sampling import CONDITIONS, OFFSETS
from landsafe.logs import Progress

__all__ = ["SampleResult", "STATUS_FLAGS", "CONDITION_ATTRS", "run_shard", "shard_dataset", "touchdown_simulator",
           "position_radius", "run_case_shard"]

log = logging.getLogger("landsafe.campaigns.shards")

#: status codes of the ``status`` variable (CF flag_values / flag_meanings)
STATUS_FLAGS = {"stable": 0, "unstable": 1, "failed": 2}

#: units and long names of the sampled variables (SI)
CONDITION_ATTRS = {
    "v_vertical": ("m s-1", "vertical touchdown velocity v_v (Table 6-1)"),
    "v_horizontal": ("m s-1", "horizontal touchdown velocity v_h (Table 6-1)"),
    "azimuth": ("rad", "ground-track azimuth chi (Table 6-1)"),
    "roll": ("rad", "roll attitude Phi about the vertical body axis (Table 6-1)"),
    "pitch": ("rad", "pitch attitude Theta (Table 6-1)"),
    "yaw": ("rad", "yaw attitude Psi (Table 6-1)"),
    "x_offset": ("m", "touchdown position of the lander centre relative to the feature, x (Fig. 6-17)"),
    "y_offset": ("m", "touchdown position of the lander centre relative to the feature, y (Fig. 6-17)"),
}


@dataclass(frozen=True)
class SampleResult:
    """What the shell keeps of one simulation: status, reason ("" if ok), extreme-value measures (SI)."""

    status: str
    reason: str = ""
    measures: Mapping[str, float] = field(default_factory=dict)


Simulate = Callable[[Mapping[str, float]], SampleResult]


def _safe_run(simulate: Simulate, cond: Mapping[str, float], names: Sequence[str]) -> SampleResult:
    try:
        res = simulate(cond)
        status = str(res.status)
        if status not in STATUS_FLAGS:
            raise ValueError(f"simulator returned unknown status {status!r}")
        measures = {k: float(res.measures.get(k, math.nan)) for k in names}
        return SampleResult(status, str(res.reason or ""), measures)
    except Exception as exc:  # noqa: BLE001 -- a diverging sample is a flagged row, never a crash
        return SampleResult("failed", f"{type(exc).__name__}: {exc}", {k: math.nan for k in names})


def run_shard(conditions: Mapping[str, np.ndarray], indices: Sequence[int], simulate: Simulate,
              measures: Mapping[str, tuple[str, str]], logger: logging.Logger | None = None) -> xr.Dataset:
    """Simulate the samples ``indices`` (their conditions from ``sample_conditions``) -> Dataset.

    ``measures`` maps measure names to (units, long_name) (``landsafe.touchdown.MEASURES``).
    """
    logger = logger or log
    idx = np.asarray(indices, dtype=np.int64)
    names = list(measures)
    values = {k: np.full(idx.size, np.nan) for k in names}
    status = np.empty(idx.size, dtype=np.int8)
    reasons = []
    progress = Progress(idx.size, logger, label="samples", every_s=30.0)
    for j in range(idx.size):
        cond = {k: float(conditions[k][j]) for k in (*CONDITIONS, *OFFSETS)}
        t0 = time.perf_counter()
        res = _safe_run(simulate, cond, names)
        logger.debug("sample %d: %s in %.2f s", idx[j], res.status, time.perf_counter() - t0)
        if res.status == "failed":
            logger.warning("sample %d failed: %s", idx[j], res.reason)
        status[j] = STATUS_FLAGS[res.status]
        reasons.append(res.reason)
        for k in names:
            values[k][j] = res.measures[k]
        progress.update()
    return shard_dataset(idx, conditions, values, status, reasons, measures)


def shard_dataset(idx, conditions, values, status, reasons, measures) -> xr.Dataset:
    """Dataset of samples with CF attributes on every variable (dimension ``sample``)."""
    data = {}
    for k in (*CONDITIONS, *OFFSETS):
        units, long_name = CONDITION_ATTRS[k]
        data[k] = ("sample", np.asarray(conditions[k], dtype=float), {"units": units, "long_name": long_name})
    for k, (units, long_name) in measures.items():
        data[k] = ("sample", np.asarray(values[k], dtype=float), {"units": units, "long_name": long_name})
    data["status"] = ("sample", np.asarray(status, dtype=np.int8),
                      {"long_name": "outcome of the touchdown simulation", "units": "1",
                       "flag_values": np.array(list(STATUS_FLAGS.values()), dtype=np.int8),
                       "flag_meanings": " ".join(STATUS_FLAGS)})
    data["reason"] = ("sample", np.asarray(reasons, dtype=object),
                      {"long_name": "why a simulation failed or ended early (empty if it did not)", "units": "1"})
    coords = {"sample": ("sample", np.asarray(idx, dtype=np.int64),
                         {"standard_name": "realization", "long_name": "sample index i of the case (6.2)",
                          "units": "1"})}
    return xr.Dataset(data, coords=coords)


def case_terrain(case):
    """The terrain of a campaign case: its slope plane with its feature at the origin (6.2)."""
    from landsafe.touchdown.terrain import feature_terrain, plane_terrain

    feature = case.feature.build()
    return plane_terrain(case.slope_deg) if feature is None else feature_terrain(feature, case.slope_deg)


def touchdown_simulator(case, spec, settings: Mapping | None = None) -> tuple[Simulate, dict]:
    """``simulate`` closure and MEASURES for a case with the real simulator (``landsafe.touchdown``).

    The terrain is the case's slope plane, with its feature at the origin; the sampled offsets
    place the lander centre relative to it.
    """
    from landsafe.touchdown import MEASURES, TouchdownConditions, simulate_touchdown
    from landsafe.schema import typed
    from landsafe.touchdown.config import TouchdownConfig

    touchdown_settings = typed(settings, TouchdownConfig)
    terrain = case_terrain(case)

    def simulate(cond: Mapping[str, float]) -> SampleResult:
        res = simulate_touchdown(spec, terrain, TouchdownConditions(**cond), soil=case.soil, gravity=case.gravity,
                                 settings=touchdown_settings, record=False)
        return SampleResult(res.status, res.reason, res.measures)

    return simulate, {k: (v[0], v[1]) for k, v in MEASURES.items()}


def position_radius(case, spec) -> float:
    """Radius (m) of the touchdown-position disc of a case: the feature's zone of influence (Fig. 6-17)."""
    feature = case.feature.build()
    return 0.0 if feature is None else float(feature.zone_of_influence(spec.footprint_diameter))


def run_case_shard(case_id: str, shard: int, seed: int, sampling: Mapping, lander_file,
                   touchdown: Mapping | None = None, simulate: Simulate | None = None,
                   measures: Mapping[str, tuple[str, str]] | None = None,
                   logger: logging.Logger | None = None) -> xr.Dataset:
    """Shard ``shard`` of case ``case_id``: sample its conditions (6.2.1) and simulate each.

    ``simulate``/``measures`` default to the real touchdown simulator for the case.
    """
    from landsafe.campaigns.cases import parse_case
    from landsafe.campaigns.config import SamplingConfig
    from landsafe.campaigns.sampling import check_sample_count, n_dimensions, ranges_si, sample_conditions, shard_indices
    from landsafe.lander import load_lander_spec
    from landsafe.schema import typed

    logger = logger or log
    cfg = typed(sampling, SamplingConfig)
    case = parse_case(case_id)
    spec = load_lander_spec(lander_file)
    radius = position_radius(case, spec)
    check_sample_count(cfg.n_samples, n_dimensions(radius > 0), cfg.oversampling_factor, case_id)
    idx = list(shard_indices(cfg.n_samples, cfg.shard_size, shard))
    from landsafe.campaigns.proposal import Proposal
    box = ranges_si(cfg.ranges)
    conditions = sample_conditions(seed, case_id, idx, box, radius, Proposal.from_sampling(cfg, box))
    if simulate is None:
        simulate, measures = touchdown_simulator(case, spec, touchdown)
    if measures is None:
        raise ValueError("run_case_shard: an injected simulator needs its measures (name -> (units, long_name))")
    logger.info("case %s shard %d: samples %d..%d, position radius %.3f m", case_id, shard, idx[0], idx[-1], radius)
    ds = run_shard(conditions, idx, simulate, measures, logger)
    ds.attrs["position_radius_m"] = radius
    return ds
