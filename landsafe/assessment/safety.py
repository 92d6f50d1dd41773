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


def _apply(t: Affine, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Affine map of coordinate arrays (affine's ``*`` on tuples is deprecated)."""
    return t.a * x + t.b * y + t.c, t.d * x + t.e * y + t.f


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
    ``assessed = 0``.
    """
    p = np.asarray(p_fail_pixels, dtype=float)
    if p.ndim != 2:
        raise ValueError(f"failure map must be 2-D, got shape {p.shape}")
    ny, nx = (int(v) for v in cell_shape)
    # Only the pixels under the cell grid matter (a 1 km zone is 4 % of a 5 km DTM): crop first.
    gx, gy = _apply(cell_transform, np.array([0.0, nx, 0.0, nx]), np.array([0.0, 0.0, ny, ny]))
    pc, pr = _apply(~pixel_transform, gx, gy)
    r0, r1 = max(0, int(np.floor(pr.min())) - 1), min(p.shape[0], int(np.ceil(pr.max())) + 1)
    c0, c1 = max(0, int(np.floor(pc.min())) - 1), min(p.shape[1], int(np.ceil(pc.max())) + 1)
    if r1 <= r0 or c1 <= c0:
        return CellAggregate(np.full((ny, nx), np.nan), np.zeros((ny, nx)))
    p = p[r0:r1, c0:c1]
    pixel_transform = pixel_transform @ Affine.translation(c0, r0)
    rows, cols = np.indices(p.shape)
    x, y = _apply(pixel_transform, cols.ravel() + 0.5, rows.ravel() + 0.5)
    cc, cr = _apply(~cell_transform, x, y)
    cc = np.floor(cc).astype(np.int64)
    cr = np.floor(cr).astype(np.int64)
    inside = (cc >= 0) & (cc < nx) & (cr >= 0) & (cr < ny)
    idx = (cr * nx + cc)[inside]
    vals = p.ravel()[inside]
    valid = np.isfinite(vals)
    n_cells = ny * nx
    n_all = np.bincount(idx, minlength=n_cells).astype(float)
    n_valid = np.bincount(idx[valid], minlength=n_cells).astype(float)
    total = np.bincount(idx[valid], weights=vals[valid], minlength=n_cells)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(n_valid > 0, total / n_valid, np.nan)
        assessed = np.where(n_all > 0, n_valid / n_all, 0.0)

    empty = np.flatnonzero(n_all == 0)
    if empty.size:  # cells smaller than a pixel: the pixel under the cell centre
        er, ec = np.divmod(empty, nx)
        ex, ey = _apply(cell_transform, ec + 0.5, er + 0.5)
        pc, pr = _apply(~pixel_transform, ex, ey)
        pc = np.floor(pc).astype(np.int64)
        pr = np.floor(pr).astype(np.int64)
        on = (pc >= 0) & (pc < p.shape[1]) & (pr >= 0) & (pr < p.shape[0])
        v = np.full(empty.size, np.nan)
        v[on] = p[pr[on], pc[on]]
        ok = np.isfinite(v)
        mean[empty[ok]] = v[ok]
        assessed[empty[ok]] = 1.0
    return CellAggregate(mean.reshape(ny, nx), assessed.reshape(ny, nx))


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

    ``results[mode][dispersion]``; values are fractions (unit "1"); ``thesis_*`` columns carry
    Table 8-8 for orientation (a different site: Connecting Ridge, not ours).
    """
    rows = []
    for mode, by_disp in results.items():
        row: dict = {"mode": mode, "label": labels.get(mode, mode)}
        for disp, res in by_disp.items():
            for key, value in asdict(res).items():
                row[f"{key}_{disp}"] = value
            row[f"p_safe_if_unassessed_safe_{disp}"] = res.p_safe_if_unassessed_safe
        ref = THESIS_TABLE_8_8.get(mode)
        row["thesis_p_safe_p0"] = ref[0] / 100 if ref else float("nan")
        row["thesis_p_safe_p1"] = ref[1] / 100 if ref else float("nan")
        rows.append(row)
    return rows
