"""Adjacency of the HDA graph: visible AND reachable (Annex A5, "Adjacency", eq. 8 masking).

Node i is adjacent to node j (``g_ij = 1``) if the cell-centre distance is within the sensors'
footprint radius (``G_VIS``) and within the divert range (``G_DIVERG``) - circular FOV and
omnidirectional divert as in the case study. The visible radius at a gate is
``altitude * tan(FOV / 2)`` (8.3: 1000 m and a 20 deg LIDAR FOV give 176 m); the score needs
slope and roughness (LIDAR) and illumination (navigation camera), so a cell is visible when both
sensors see it. The same relative offsets apply at every node, so the transition-matrix builder
uses the stencil; :func:`adjacency_matrix` gives G explicitly (sparse) for small grids.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp


def footprint_radius(altitude_m: float, fov_deg: float) -> float:
    """Radius on flat ground seen from ``altitude_m`` by a sensor with full cone angle ``fov_deg``."""
    if altitude_m <= 0 or not 0 < fov_deg < 180:
        raise ValueError(f"gate altitude must be > 0 and FOV in (0, 180) deg (got {altitude_m} m, {fov_deg} deg)")
    return altitude_m * math.tan(math.radians(fov_deg) / 2.0)


def adjacency_radius(altitude_m: float, lidar_fov_deg: float, camera_fov_deg: float, divert_range_m: float) -> float:
    """Largest centre distance of an adjacent cell: min(visible radius, divert range)."""
    if divert_range_m < 0:
        raise ValueError(f"divert range must be >= 0 (got {divert_range_m} m)")
    visible = min(footprint_radius(altitude_m, lidar_fov_deg), footprint_radius(altitude_m, camera_fov_deg))
    return min(visible, divert_range_m)


def stencil(cell_size: float, radius: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Offsets (d_row, d_col) of the cells within ``radius`` of a cell, and their distances (m).

    Ordered by distance, then d_row, then d_col: the order of the greedy tie rule.
    """
    n = int(math.floor(radius / cell_size + 1e-9))
    dr, dc = np.meshgrid(np.arange(-n, n + 1), np.arange(-n, n + 1), indexing="ij")
    dist = cell_size * np.hypot(dr, dc)
    inside = dist <= radius * (1 + 1e-12)
    dr, dc, dist = dr[inside], dc[inside], dist[inside]
    order = np.lexsort((dc, dr, dist))
    return dr[order].astype(np.int64), dc[order].astype(np.int64), dist[order]


def adjacency_matrix(shape: tuple[int, int], cell_size: float, radius: float) -> sp.csc_matrix:
    """G (n x n, n = rows * cols) with g_ij = 1 if node i is visible and reachable from node j."""
    nrows, ncols = shape
    dr, dc, _ = stencil(cell_size, radius)
    rows, cols = np.divmod(np.arange(nrows * ncols), ncols)
    ti = rows[None, :] + dr[:, None]
    tj = cols[None, :] + dc[:, None]
    ok = (ti >= 0) & (ti < nrows) & (tj >= 0) & (tj < ncols)
    src = np.broadcast_to(np.arange(nrows * ncols)[None, :], ti.shape)
    g = sp.csc_matrix((np.ones(int(ok.sum())), ((ti * ncols + tj)[ok], src[ok])), shape=(nrows * ncols,) * 2)
    return g
