"""The hazard maps the flight system sees, resampled to the landing-zone cell grid (8.3).

The thesis mimics the in-situ LIDAR/camera maps with the remote-sensing slope, roughness and
shadow maps (8.3, Figure 8-3 and 8-2 d). Here the terrain stage's rasters (slope in deg,
roughness in m, illumination in 8-bit DN) are averaged over each cell: the mean of the raster
pixels whose centres fall inside the cell (NaN pixels ignored; ``landsafe.raster.cell_means``).
A cell that holds no pixel centre with valid data (raster coarser than the cells, or only NaN
pixels) takes the pixel under its centre; what is still NaN has no data and is never a landing
alternative.
"""

from __future__ import annotations

import numpy as np
from affine import Affine

from landsafe.dispersion.initial_dispersion import CellGrid
from landsafe.raster import cell_means


def resample_to_cells(values: np.ndarray, transform: Affine, grid: CellGrid) -> np.ndarray:
    """Cell means of a raster (``values`` on ``transform``) over ``grid``; shape ``grid.shape``."""
    return cell_means(values, transform, grid.transform, grid.shape)[0]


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
