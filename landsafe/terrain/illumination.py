"""Illumination of a DTM for a sun azimuth and elevation (thesis 8.1, 9.3), and a hillshade.

The thesis mimicked the landing zone's lighting with a NAC image taken at a representative sun
position (8.1: azimuth 143.3 deg, elevation 1.12 deg at Connecting Ridge) and asks in 9.3 that
it be simulated from the same DTM. Here:

* **cast shadows** by horizon casting along the sun direction: node p is shadowed if some node q
  towards the sun, at horizontal distance d, rises above the sun ray, z_q - z_p > d tan(e).
  The maximum "shadow surface" M(p) = max_q (z_q - d tan e) obeys the recurrence
  M(p) = max(z(q1), M(q1)) - L tan e with q1 one step L towards the sun, so one sweep from the
  sun-side edge gives the exact answer on the grid lines (linear interpolation between the two
  nodes straddling q1): O(N) for N pixels. Terrain beyond the DTM edge casts no shadow;
  nodata casts none either.
* **local incidence** i for lit nodes: cos i = n . s with the surface normal n from central
  differences and the unit vector s to the sun; self-shadowed slopes (cos i <= 0) are shadow.

8-bit encoding of :func:`illumination_map`, a grey-value image like the NAC image the thesis
used: 0 = no light (cast or self shadow, and nodes without a DTM height, where nothing is known
to be lit), 1..255 = lit, 1 + round(254 cos i). No nodata value is declared: every value is an
image grey value (the DTM's voids are nodata in the slope/roughness rasters). :func:`hillshade` is the usual shaded relief (no cast shadows), 1..255,
0 = nodata.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["cast_shadow", "incidence_cosine", "illumination_map", "hillshade", "ILLUMINATION_SHADOW"]

ILLUMINATION_SHADOW = 0


@numba.njit(cache=True, nogil=True)
def _sweep(z, drow, tan_e_step, shadow):
    """Shadow sweep with the sun towards column index -1 (i.e. coming from the left edge).

    z: heights (NaN = no occluder); drow: row offset of the sun-ward point one column to the
    left; tan_e_step: L tan(e) for that step (m). shadow[i, j] = True where cast-shadowed.
    """
    rows, cols = z.shape
    m_prev = np.full(rows, -np.inf)   # max(z, M) of the previous (sun-ward) column
    m_cur = np.empty(rows)
    for j in range(cols):
        for i in range(rows):
            if j == 0:
                m = -np.inf
            else:
                r = i + drow
                r0 = math.floor(r)
                f = r - r0
                if r0 < 0 or r0 > rows - 1 or (f > 0.0 and r0 + 1 > rows - 1):
                    m = -np.inf
                elif f == 0.0:
                    m = m_prev[r0]
                else:
                    m = (1.0 - f) * m_prev[r0] + f * m_prev[r0 + 1]
                m -= tan_e_step
            zi = z[i, j]
            shadow[i, j] = math.isfinite(zi) and zi < m
            if math.isfinite(zi):
                m_cur[i] = max(zi, m)
            else:
                m_cur[i] = m
        for i in range(rows):
            m_prev[i] = m_cur[i]


def cast_shadow(z: np.ndarray, pixel_size: float, sun_azimuth_deg: float, sun_elevation_deg: float) -> np.ndarray:
    """Boolean cast-shadow mask of heights ``z`` (m, north-up, rows southwards) for the given sun.

    ``sun_azimuth_deg`` clockwise from grid north; elevation above the horizontal. A sun below the
    horizon shadows every valid node.
    """
    z = np.asarray(z, dtype=np.float64)
    if sun_elevation_deg <= 0.0:
        return np.isfinite(z)
    az = math.radians(sun_azimuth_deg)
    dcol, drow = math.sin(az), -math.cos(az)   # unit step towards the sun in (col, row)
    transpose = abs(drow) > abs(dcol)
    if transpose:   # sweep along the dominant axis: make it the column axis
        z, dcol, drow = z.T, drow, dcol
    flip = dcol > 0  # the sweep assumes the sun on the left (towards column -1)
    if flip:
        z = z[:, ::-1]
    step = 1.0 / abs(dcol)                      # pixels travelled per column
    shadow = np.empty(z.shape, dtype=np.bool_)
    _sweep(np.ascontiguousarray(z), drow * step, step * pixel_size * math.tan(math.radians(sun_elevation_deg)), shadow)
    if flip:
        shadow = shadow[:, ::-1]
    return shadow.T if transpose else shadow


def incidence_cosine(z: np.ndarray, pixel_size: float, sun_azimuth_deg: float, sun_elevation_deg: float) -> np.ndarray:
    """cos of the local incidence angle (surface normal vs. sun direction); NaN where undefined."""
    z = np.asarray(z, dtype=np.float64)
    dz_drow, dz_dcol = np.gradient(z, pixel_size)
    gx, gy = dz_dcol, -dz_drow                   # east, north
    az, el = math.radians(sun_azimuth_deg), math.radians(sun_elevation_deg)
    sx, sy, sz = math.sin(az) * math.cos(el), math.cos(az) * math.cos(el), math.sin(el)
    return (-gx * sx - gy * sy + sz) / np.sqrt(1.0 + gx * gx + gy * gy)


def illumination_map(z: np.ndarray, pixel_size: float, sun_azimuth_deg: float, sun_elevation_deg: float) -> np.ndarray:
    """8-bit illumination: 0 = shadow or no height, 1..255 = lit (1 + round(254 cos i))."""
    cos_i = incidence_cosine(z, pixel_size, sun_azimuth_deg, sun_elevation_deg)
    shadow = cast_shadow(z, pixel_size, sun_azimuth_deg, sun_elevation_deg)
    lit = np.isfinite(cos_i) & (cos_i > 0.0) & ~shadow
    out = np.where(lit, 1.0 + np.rint(254.0 * np.clip(cos_i, 0.0, 1.0)), ILLUMINATION_SHADOW)
    return out.astype(np.uint8)


def hillshade(z: np.ndarray, pixel_size: float, sun_azimuth_deg: float = 315.0, sun_elevation_deg: float = 45.0) -> np.ndarray:
    """Shaded relief, 8 bit: 1 + round(254 max(cos i, 0)), 0 = nodata (gdaldem's defaults: 315 / 45 deg)."""
    cos_i = incidence_cosine(z, pixel_size, sun_azimuth_deg, sun_elevation_deg)
    out = np.where(np.isfinite(cos_i), 1.0 + np.rint(254.0 * np.clip(cos_i, 0.0, 1.0)), 0.0)
    return out.astype(np.uint8)
