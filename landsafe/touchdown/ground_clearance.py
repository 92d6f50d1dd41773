"""Ground clearance d_gc (thesis 3.4.2, eq. 3.11, eq. 6.13, Fig. 3-11).

d_gc = z_Lander - z_Terrain: the distance between the platform's lowest structural point (the
belly envelope of the spec, sampled as rings of points) and the terrain's highest protuberance
within the footpad circumference. Reading for sloped terrain: both heights are measured along
the normal of the mean (tilted) plane, so a level lander on a plane reads its belly height
above that plane, and a boulder or crater rim inside the footprint lowers the clearance by its
height above the plane. The footprint circumference is the circle about the pads' centroid
through their mean distance from it, sampled on a polar grid; the terrain grid it reads is
dilated by the sampling spacing (``clearance_radius``), so a narrow peak between samples is not
missed (the reading is conservative by at most that radius outside the circle).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from landsafe.touchdown.terrain import bilinear, grid_cell
from landsafe.touchdown.slots import TP_GX, TP_GY, TP_HAS_GRID, TP_NX, TP_NY, TP_PIXEL, TP_RAMP_NORMAL, TP_X0, TP_Y0

FOOTPRINT_SAMPLES_RADIAL = 8
FOOTPRINT_SAMPLES_ANGULAR = 48


def clearance_radius(footprint_radius: float) -> float:
    """Dilation radius [m] that covers the gaps between the footprint samples (see module doc)."""
    return footprint_radius * max(1.0 / FOOTPRINT_SAMPLES_RADIAL, 2.0 * math.pi / FOOTPRINT_SAMPLES_ANGULAR)


def footprint_offsets() -> np.ndarray:
    """Unit-disc sample offsets (m, 2) for the 'within the footpad circumference' maximum."""
    pts = [(0.0, 0.0)]
    for i in range(1, FOOTPRINT_SAMPLES_RADIAL + 1):
        r = i / FOOTPRINT_SAMPLES_RADIAL
        for k in range(FOOTPRINT_SAMPLES_ANGULAR):
            a = 2.0 * math.pi * (k + 0.5 * (i % 2)) / FOOTPRINT_SAMPLES_ANGULAR
            pts.append((r * math.cos(a), r * math.sin(a)))
    return np.array(pts)


@numba.njit(cache=True, inline="always")
def residual_height(tp, raw, x, y) -> float:
    """Feature/DTM height above the plane [m] at (x, y), bilinear on the raw terrain grid."""
    if tp[TP_HAS_GRID] == 0.0:
        return 0.0
    i, j, tx, ty = grid_cell(tp[TP_X0], tp[TP_Y0], tp[TP_PIXEL], int(tp[TP_NX]), int(tp[TP_NY]), x, y)
    if i < 0:
        return 0.0
    return bilinear(raw, i, j, tx, ty)


@numba.njit(cache=True)
def ground_clearance_kernel(belly_w, pads, tp, raw, offsets) -> float:
    """Eq. 3.11 [m]: lowest belly point minus highest terrain point in the footprint, along the
    mean-plane normal ``tp[TP_RAMP_NORMAL:]``. belly_w (m, 3) and pads (n, 3) in the world frame."""
    nx, ny, nz = tp[TP_RAMP_NORMAL], tp[TP_RAMP_NORMAL + 1], tp[TP_RAMP_NORMAL + 2]
    low = np.inf
    for k in range(belly_w.shape[0]):
        d = belly_w[k, 0] * nx + belly_w[k, 1] * ny + belly_w[k, 2] * nz
        if d < low:
            low = d
    cx = 0.0
    cy = 0.0
    n = pads.shape[0]
    for i in range(n):
        cx += pads[i, 0]
        cy += pads[i, 1]
    cx /= n
    cy /= n
    r = 0.0
    for i in range(n):
        r += math.sqrt((pads[i, 0] - cx) ** 2 + (pads[i, 1] - cy) ** 2)
    r /= n
    gx, gy = tp[TP_GX], tp[TP_GY]
    high = -np.inf
    for k in range(offsets.shape[0]):
        x = cx + r * offsets[k, 0]
        y = cy + r * offsets[k, 1]
        z = gx * x + gy * y + residual_height(tp, raw, x, y)
        d = x * nx + y * ny + z * nz
        if d > high:
            high = d
    return low - high
