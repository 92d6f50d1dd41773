"""Landing-safety probabilities (thesis eq. 1.3, 8.4, Table 8-8).

P_safe = 1 - sum_i P_land,i * P_fail|land in cell i (eq. 1.3), once with the open-loop
dispersion P0 and once with the post-HDA dispersion P1 (8.3).

Failure maps live on the DTM grid, the dispersion on its landing-zone cell grid (both in the
DTM's CRS). The map is aggregated onto the cells as the **mean of the pixel probabilities whose
centres fall inside the cell** over the pixels with data, which is P_fail | land in the cell
when the touchdown point is uniform within the cell. A cell smaller than a pixel (no pixel
centre inside) takes the pixel under its centre.

Unassessed mass is never counted as safe. Each cell's probability mass splits into an assessed
part (fraction of its pixels with data) and a no-data part; mass outside the landing zone
(1 - sum P) is unassessed too. Then, exactly::

    P_safe + P_fail + P_nodata + P_outside = 1,

and P_safe is the thesis's 1 - P_fail when both unassessed parts vanish. ``P_safe_if_unassessed_safe``
= 1 - P_fail is also reported, the optimistic reading, so a reviewer sees the spread.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Mapping

import numpy as np
from affine import Affine

from landsafe.raster import cell_means

__all__ = ["CellAggregate", "aggregate_to_cells", "SafetyResult", "landing_safety", "safety_table",
           "THESIS_TABLE_8_8"]

#: Table 8-8 of the thesis (Connecting Ridge site, RLL): P_safe in % without / with HDA.
THESIS_TABLE_8_8 = {
    "instability": (99.85, 99.99),
    "ground_contact": (95.96, 99.99),
    "primary_stroke": (99.97, 99.99),
    "secondary_compression": (99.61, 99.82),
    "secondary_tension": (99.55, 99.34),
}


@dataclass(frozen=True)
class CellAggregate:
    """A failure map on the dispersion cell grid.

    ``p_fail``: mean P_fail over the cell's pixels with data (NaN if none);
    ``assessed``: fraction of the cell's pixels with data, in [0, 1].
    """

    p_fail: np.ndarray
    assessed: np.ndarray


def aggregate_to_cells(p_fail_pixels: np.ndarray, pixel_transform: Affine,
                       cell_transform: Affine, cell_shape: tuple[int, int]) -> CellAggregate:
    """Aggregate a pixel map onto a cell grid (mean of pixel centres inside each cell).

    Both transforms are rasterio/affine pixel -> map transforms in the same CRS (the caller
    checks the CRS). Pixels outside the cell grid are ignored; cells outside the DTM have
    ``assessed = 0``; a cell holding no pixel centre takes the pixel under its centre
    (``landsafe.raster.cell_means``).
    """
    mean, assessed = cell_means(p_fail_pixels, pixel_transform, cell_transform, cell_shape)
    return CellAggregate(mean, assessed)


_ROUNDING = 1e-12  # landing probabilities this far below 0 are round-off, not data errors


@dataclass(frozen=True)
class SafetyResult:
    """One row half of Table 8-8 (one failure mode, one dispersion); all probabilities in [0, 1]."""

    p_safe: float
    p_fail: float
    p_nodata: float
    p_outside: float

    @property
    def p_safe_if_unassessed_safe(self) -> float:
        return 1.0 - self.p_fail


def landing_safety(p_land: np.ndarray, cells: CellAggregate) -> SafetyResult:
    """Eq. 1.3 with unassessed mass kept apart (see module doc).

    ``p_land``: probability per cell (sums to <= 1; the remainder fell outside the zone).
    """
    p = np.asarray(p_land, dtype=float)
    if p.shape != cells.p_fail.shape:
        raise ValueError(f"dispersion grid {p.shape} and aggregated failure map {cells.p_fail.shape} differ")
    if not np.all(np.isfinite(p)) or np.any(p < -_ROUNDING):
        raise ValueError(f"landing probabilities must be finite and >= 0 (min {np.nanmin(p)!r})")
    p = np.maximum(p, 0.0)  # round-off of the transition-matrix product, |p| <= _ROUNDING
    total = float(p.sum())
    if total > 1.0 + 1e-9:
        raise ValueError(f"landing probabilities sum to {total:.12g} > 1")
    assessed_mass = p * cells.assessed
    f = np.where(cells.assessed > 0, cells.p_fail, 0.0)
    p_fail = float(np.sum(assessed_mass * f))
    p_safe = float(np.sum(assessed_mass * (1.0 - f)))
    p_nodata = float(np.sum(p * (1.0 - cells.assessed)))
    p_outside = max(0.0, 1.0 - total)
    return SafetyResult(p_safe=p_safe, p_fail=p_fail, p_nodata=p_nodata, p_outside=p_outside)


def safety_table(results: Mapping[str, Mapping[str, SafetyResult]], labels: Mapping[str, str]) -> list[dict]:
    """Rows in the layout of Table 8-8: one per mode, columns per dispersion (``p0``, ``p1``).

    ``results[name][dispersion]``: ``name`` a mode (the estimate map) or ``{mode}_upper`` (its
    95 % bound map), which fills the row's ``p_fail_upper_*`` and ``p_safe_lower_*`` (NaN when a
    mode has no bound map). Values are fractions (unit "1"); ``thesis_*`` columns carry Table 8-8
    for orientation (a different site: Connecting Ridge, not ours).
    """
    rows = []
    for mode, by_disp in results.items():
        if mode.endswith("_upper"):
            continue
        row: dict = {"mode": mode, "label": labels.get(mode, mode)}
        upper = results.get(f"{mode}_upper", {})
        for disp, res in by_disp.items():
            for key, value in asdict(res).items():
                row[f"{key}_{disp}"] = value
            ub = upper.get(disp)
            row[f"p_fail_upper_{disp}"] = ub.p_fail if ub else float("nan")
            row[f"p_safe_lower_{disp}"] = ub.p_safe if ub else float("nan")
            row[f"p_safe_if_unassessed_safe_{disp}"] = res.p_safe_if_unassessed_safe
        ref = THESIS_TABLE_8_8.get(mode)
        row["thesis_p_safe_p0"] = ref[0] / 100 if ref else float("nan")
        row["thesis_p_safe_p1"] = ref[1] / 100 if ref else float("nan")
        rows.append(row)
    return rows
