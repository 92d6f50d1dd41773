"""Which touchdowns of a campaign failed which mode, and "any failure" per touchdown (6.2.2, 8.2).

The modes share their touchdowns, so the joint event "any of the slope-driven modes failed"
is counted on each touchdown directly: no assumption on how the modes depend on each other is
needed for it (issue 22 item 4). The rule per mode is that of
:func:`landsafe.stats.exceedance.exceedance_probability` (``side`` and ``limit`` from the case
record; a failed simulation exceeds every limit under ``failed_runs: count_as_failure`` and is
left out under ``exclude``).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import xarray as xr

from landsafe.campaigns.shards import STATUS_FLAGS
from landsafe.stats.case_statistics import FAILURE_MODES

__all__ = ["JOINT", "SLOPE_MODES", "touchdown_failures"]

#: The modes whose failure model is a curve of the slope (8.2.1, 8.2.2); ground contact is
#: modelled from the flat case's clearance and the roughness (8.2.3), not from these touchdowns.
SLOPE_MODES = ("instability", "primary_stroke", "secondary_compression", "secondary_tension")
#: Key of the joint indicator: any of :data:`SLOPE_MODES` failed on the touchdown.
JOINT = "any"


def touchdown_failures(ds: xr.Dataset, record: Mapping, failed_runs: str = "count_as_failure"
                       ) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """Per-touchdown failure indicators of every measured mode and of :data:`JOINT`.

    Parameters
    ----------
    ds
        The campaign (``results/campaigns/{case}.nc``).
    record
        Its case-statistics record (limits and sides per mode, ``results/statistics/{case}.json``).
    failed_runs
        ``count_as_failure`` or ``exclude`` (``statistics.failed_runs``).

    Returns
    -------
    (indicators, kept)
        mode -> bool array over the kept touchdowns (``JOINT`` over the slope modes measured),
        and the bool mask of kept touchdowns over the campaign's samples.
    """
    if failed_runs not in ("count_as_failure", "exclude"):
        raise ValueError(f"failed_runs must be 'count_as_failure' or 'exclude', got {failed_runs!r}")
    crashed = ds["status"].values == STATUS_FLAGS["failed"]
    kept = ~crashed if failed_runs == "exclude" else np.ones(crashed.shape, bool)
    out: dict[str, np.ndarray] = {}
    for mode, (measure, _) in FAILURE_MODES.items():
        m = record.get("modes", {}).get(mode, {})
        if m.get("status") != "ok" or measure not in ds:
            continue
        if m.get("side") not in ("below", "above") or "limit" not in m:
            raise ValueError(f"case record {record.get('case', '?')}: mode {mode!r} has no side/limit")
        y = np.where(crashed, np.nan, ds[measure].values.astype(float))
        with np.errstate(invalid="ignore"):
            beyond = (y <= m["limit"]) if m["side"] == "below" else (y >= m["limit"])
        out[mode] = (beyond | np.isnan(y))[kept]
    slope = [out[m] for m in SLOPE_MODES if m in out]
    if slope:
        out[JOINT] = np.logical_or.reduce(slope)
    return out, kept
