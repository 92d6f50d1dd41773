"""The hazard maps the flight system sees, resampled to the landing-zone cell grid (8.3).

The thesis mimics the in-situ LIDAR/camera maps with the remote-sensing slope, roughness and
shadow maps (8.3, Figure 8-3 and 8-2 d). Here the terrain stage's rasters (slope in deg,
roughness in m, illumination in 8-bit DN) are averaged over each cell: the mean of the raster
pixels whose centres fall inside the cell (NaN pixels ignored). A cell that holds no pixel
centre with valid data (raster coarser than the cells, or only NaN pixels) takes the pixel under
its centre; what is still NaN has no data and is never a landing alternative.
"""

from __future__ import annotations

import numpy as np
from affine import Affine

from landsafe.dispersion.initial_dispersion import CellGrid


def resample_to_cells(values: np.ndarray, transform: Affine, grid: CellGrid) -> np.ndarray:
    """Cell means of a raster (``values`` on ``transform``) over ``grid``; shape ``grid.shape``."""
    values = np.asarray(values, dtype=float)
    if values.ndim != 2:
        raise ValueError(f"hazard raster must be 2-D (got shape {values.shape})")
    inv = ~transform
    # raster window that covers the zone (its four corners, any raster orientation)
    xs = [grid.x_min, grid.x_min + grid.shape[1] * grid.cell_size]
    ys = [grid.y_max, grid.y_max - grid.shape[0] * grid.cell_size]
    cols, rows = zip(*[inv @ (x, y) for x in xs for y in ys])
    r0 = max(0, int(np.floor(min(rows))) - 1)
    r1 = min(values.shape[0], int(np.ceil(max(rows))) + 1)
    c0 = max(0, int(np.floor(min(cols))) - 1)
    c1 = min(values.shape[1], int(np.ceil(max(cols))) + 1)
    nrows, ncols = grid.shape
    total = np.zeros(grid.n_nodes)
    count = np.zeros(grid.n_nodes)
    if r1 > r0 and c1 > c0:
        rr, cc = np.meshgrid(np.arange(r0, r1) + 0.5, np.arange(c0, c1) + 0.5, indexing="ij")
        x, y = transform @ (cc, rr)
        ci = np.floor((x - grid.x_min) / grid.cell_size).astype(np.int64)
        ri = np.floor((grid.y_max - y) / grid.cell_size).astype(np.int64)
        v = values[r0:r1, c0:c1]
        ok = (ci >= 0) & (ci < ncols) & (ri >= 0) & (ri < nrows) & np.isfinite(v)
        node = ri[ok] * ncols + ci[ok]
        total = np.bincount(node, weights=v[ok], minlength=grid.n_nodes)
        count = np.bincount(node, minlength=grid.n_nodes).astype(float)
    out = np.full(grid.n_nodes, np.nan)
    has = count > 0
    out[has] = total[has] / count[has]
    # cells without a pixel centre: nearest raster pixel under the cell centre
    empty = np.flatnonzero(~has)
    if empty.size:
        xc, yc = grid.centres()
        col_f, row_f = inv @ (xc.ravel()[empty], yc.ravel()[empty])
        pr, pc = np.floor(row_f).astype(np.int64), np.floor(col_f).astype(np.int64)
        inside = (pr >= 0) & (pr < values.shape[0]) & (pc >= 0) & (pc < values.shape[1])
        out[empty[inside]] = values[pr[inside], pc[inside]]
    return out.reshape(grid.shape)


def cell_hazard_maps(rasters: dict[str, tuple[np.ndarray, Affine]], grid: CellGrid) -> dict[str, np.ndarray]:
    """slope (deg), roughness magnitude (m) and illumination (DN) averaged over the cells.

    Roughness (eq. 7.10) is signed - positive above the mean plane (boulders), negative below
    (craters) - and both are hazards, so its magnitude is averaged (a boulder and a pit in one
    cell must not cancel).
    """
    out = {}
    for name in ("slope", "roughness", "illumination"):
        if name not in rasters:
            raise ValueError(f"hazard raster {name!r} missing (got {sorted(rasters)})")
        values, transform = rasters[name]
        values = np.abs(np.asarray(values, float)) if name == "roughness" else values
        out[name] = resample_to_cells(values, transform, grid)
    return out
