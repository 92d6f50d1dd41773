"""The terrain under the footpads: one height-field interface h(x, y) with its normal (3.4.2, 7.3).

World frame W: z up, origin on the terrain at the lander's nominal touchdown point. A
:class:`Terrain` is the sum of

* a tilted plane of slope S descending towards the horizontal ``downhill_azimuth`` chi_d
  (rad from +x towards +y): z = -tan(S) (x cos chi_d + y sin chi_d);
* optional surface features of ``landsafe.terrain.features`` (Pike crater, half-sphere boulder,
  Fig. 7-9) added to the plane (the one implementation of the terrain stage, sampled once on a
  grid, see below), or a gridded DTM patch (heights relative to the plane);
* an optional :class:`Obstacle`: the concrete block of the LEM drop tests (Table 4-2, Fig. 4-5),
  a finite block (``depth`` along the ramp) whose face, perpendicular to the ramp and to the
  downhill direction, blocks the leading pads (SPEC-INDEX "The drop-test obstacle"). In the
  kernel a pad whose sole is below half the face height is stopped by the face; higher, a pad
  whose own rim (not its vertical projection: on a slope S a pad a height delta above the ramp
  sits delta sin S uphill of the ramp point below it) overlaps the block's top rests on it (a
  pad coming down onto the edge is carried by the edge, not thrown sideways by a face it is
  already past); past the block's back edge it is on the ramp again.

Footpad contact (docs/touchdown.md). The pad sits on a ball joint and conforms to the surface,
so on the plane the sole is the plane itself. A feature is narrower than the pad can follow
(a boulder's foot is vertical), so the simulator sees each feature through the pad: its
heights are sampled on a grid and dilated by the pad disc (morphological maximum over the pad
radius) -- the height at which a level pad centred at (x, y) first touches the feature.
Heights and gradients between grid nodes are bilinear. Drake's point contact would treat such
a mesh as its convex hull (measured while planning), hence this height-field contact law.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numba
import numpy as np
from scipy import ndimage

from landsafe.numerics import norm
from landsafe.terrain.features import HalfSphereBoulder, PikeCrater
from landsafe.touchdown.slots import (TP_BLOCK_DEPTH, TP_BLOCK_RISE, TP_PAD_SOLE, TP_GX, TP_GY, TP_HAS_GRID, TP_HAS_WALL, TP_NX, TP_NY,
                                      TP_PAD_RADIUS, TP_PIXEL, TP_RAMP_NORMAL, TP_SIZE, TP_WALL_HEIGHT, TP_WALL_NORMAL,
                                      TP_WALL_POINT, TP_X0, TP_Y0)

__all__ = ["Terrain", "Obstacle", "plane_terrain", "feature_terrain", "dtm_terrain", "terrain_for",
           "FEATURE_KINDS", "pad_terrain", "grid_cell", "bilinear"]

FEATURE_KINDS = {"F": None, "flat": None, "B": HalfSphereBoulder, "boulder": HalfSphereBoulder,
                 "C": PikeCrater, "crater": PikeCrater}
"""Feature codes accepted by :func:`terrain_for` (case-name letters of 6.4 / 8.2 and long names)."""

_GRID_CELLS = 60.0      # a feature's grid has at least this many cells per diameter
_GRID_MAX_PIXEL = 0.02  # m; and cells no coarser than this (a tenth of the smallest pad radius)


@dataclass(frozen=True)
class Obstacle:
    """A block on the ramp whose uphill face stops the pads (LEM drop tests 1-3, Table 4-2).

    ``distance`` [m]: horizontal distance of the face's foot from the origin along the downhill
    direction; ``height`` [m]: face height measured perpendicular to the ramp; ``depth`` [m]:
    extent of the block along the ramp downhill of the face (a kerb; reading 0.30 m, 4.3 and
    Fig. 4-5 show a block without dimensions).
    """

    distance: float
    height: float
    depth: float = 0.30

    def __post_init__(self) -> None:
        if not (math.isfinite(self.distance) and math.isfinite(self.height) and self.height > 0.0
                and math.isfinite(self.depth) and self.depth > 0.0):
            raise ValueError(f"Obstacle: distance must be finite, height and depth > 0 m, got "
                             f"distance={self.distance!r}, height={self.height!r}, depth={self.depth!r}")


@dataclass(frozen=True, eq=False)
class Terrain:
    """Height field h(x, y) = plane + features/DTM (+ obstacle); SI units, see module docstring."""

    slope: float = 0.0
    """Slope angle S [rad], 0 <= S < 60 deg."""
    downhill_azimuth: float = 0.0
    """Horizontal direction of steepest descent chi_d [rad from +x towards +y]."""
    features: tuple = ()
    """Features of ``landsafe.terrain.features`` (objects with .height, .gradient, .radius_of_influence)."""
    dtm: tuple | None = None
    """(heights [m] (ny, nx) relative to the plane, pixel_size [m], (x0, y0) of node [0, 0] [m])."""
    obstacle: Obstacle | None = None
    _kernel: dict = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        if not (0.0 <= self.slope < math.radians(60.0)):
            raise ValueError(f"Terrain.slope must be in [0, 60) deg, got {math.degrees(self.slope)!r} deg")
        if not math.isfinite(self.downhill_azimuth):
            raise ValueError(f"Terrain.downhill_azimuth must be finite, got {self.downhill_azimuth!r}")
        if self.dtm is not None:
            heights, pixel, origin = self.dtm
            heights = np.asarray(heights, dtype=float)
            if heights.ndim != 2 or min(heights.shape) < 2 or not np.all(np.isfinite(heights)):
                raise ValueError("Terrain.dtm heights must be a finite 2-D array of at least 2 x 2 nodes")
            if not pixel > 0.0:
                raise ValueError(f"Terrain.dtm pixel_size must be > 0 m, got {pixel!r}")

    # -- plane ------------------------------------------------------------------------------
    @property
    def plane_gradient(self) -> tuple[float, float]:
        """(dz/dx, dz/dy) of the tilted plane [1]."""
        t = math.tan(self.slope)
        return -t * math.cos(self.downhill_azimuth), -t * math.sin(self.downhill_azimuth)

    @property
    def downhill(self) -> np.ndarray:
        """Unit vector in the ramp plane pointing downhill (world)."""
        c, s = math.cos(self.downhill_azimuth), math.sin(self.downhill_azimuth)
        return np.array([c * math.cos(self.slope), s * math.cos(self.slope), -math.sin(self.slope)])

    @property
    def plane_normal(self) -> np.ndarray:
        """Unit normal of the tilted plane (world, pointing up)."""
        gx, gy = self.plane_gradient
        n = np.array([-gx, -gy, 1.0])
        return n / norm(n)

    # -- exact (un-dilated) height field, numpy ----------------------------------------------
    def height(self, x, y) -> np.ndarray:
        """Terrain height [m] at (x, y) [m] (plane + features + DTM + obstacle top), vectorised."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        gx, gy = self.plane_gradient
        z = gx * x + gy * y
        for f in self.features:
            z = z + f.height(x, y)
        if self.dtm is not None:
            z = z + _bilinear_numpy(self.dtm, x, y)
        if self.obstacle is not None:
            # the top's horizontal extent (ramp-frame start at the face, length depth along the ramp)
            along = x * math.cos(self.downhill_azimuth) + y * math.sin(self.downhill_azimuth)
            d0 = self.obstacle.distance
            on_top = (along > d0) & (along < d0 + self.obstacle.depth * math.cos(self.slope))
            z = z + np.where(on_top, self.obstacle.height / math.cos(self.slope), 0.0)
        return z

    def gradient(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """(dh/dx, dh/dy) [1] at (x, y) [m] (the obstacle's top is parallel to the ramp)."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        gx, gy = self.plane_gradient
        hx = np.full(np.broadcast(x, y).shape, gx)
        hy = np.full(hx.shape, gy)
        for f in self.features:
            fx, fy = f.gradient(x, y)
            hx, hy = hx + fx, hy + fy
        if self.dtm is not None:
            heights, pixel, origin = self.dtm
            gy_grid, gx_grid = np.gradient(np.asarray(heights, dtype=float), pixel)
            hx = hx + _bilinear_numpy((gx_grid, pixel, origin), x, y)
            hy = hy + _bilinear_numpy((gy_grid, pixel, origin), x, y)
        return hx, hy

    def normal(self, x, y) -> np.ndarray:
        """Unit surface normal(s) [..., 3] at (x, y), pointing up."""
        hx, hy = self.gradient(x, y)
        n = np.stack([-hx, -hy, np.ones_like(hx)], axis=-1)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)

    # -- what the simulator's kernel reads -------------------------------------------------
    def kernel_data(self, pad_radius: float, clearance_radius: float = 0.0,
                    pad_sole: float = 0.0) -> tuple[np.ndarray, ...]:
        """(params, heights, dh/dx, dh/dy, clearance heights) for the numba kernels, cached per
        (pad radius, clearance sampling radius, pad joint height above the sole) [m].

        params: the ``TP_*`` slots of ``landsafe.touchdown.slots`` (plane gradient, grid geometry,
        obstacle face and block, ramp normal); the first three grids hold the pad-dilated feature
        heights (or the DTM) relative to the plane and their gradients, the last the feature
        heights dilated by ``clearance_radius`` only: sampled at points no farther apart than
        that radius, they give the highest protuberance inside the footprint without missing a
        narrow peak (ground clearance, eq. 3.11). See the module docstring.
        """
        key = (round(float(pad_radius), 9), round(float(clearance_radius), 9), round(float(pad_sole), 9))
        if key not in self._kernel:
            self._kernel[key] = self._build_kernel_data(*key)
        return self._kernel[key]

    def _build_kernel_data(self, pad_radius: float, clearance_radius: float, pad_sole: float):
        gx, gy = self.plane_gradient
        heights = raw = np.zeros((2, 2))
        x0 = y0 = 0.0
        pixel = 1.0
        has_grid = 0.0
        if self.features:
            extent = max(f.radius_of_influence + abs(f.center[0]) + abs(f.center[1]) for f in self.features)
            extent += max(pad_radius, clearance_radius) + 0.1
            size = min(f.radius_of_influence for f in self.features) * 2.0
            pixel = min(_GRID_MAX_PIXEL, size / _GRID_CELLS)
            n = int(math.ceil(2.0 * extent / pixel)) + 1
            x0 = y0 = -extent
            axis = x0 + pixel * np.arange(n)
            xx, yy = np.meshgrid(axis, axis)
            raw = np.zeros_like(xx)
            for f in self.features:
                raw += f.height(xx, yy)
            heights = _dilate(raw, pad_radius / pixel)
            raw = _dilate(raw, clearance_radius / pixel)
            has_grid = 1.0
        elif self.dtm is not None:
            h, pixel, origin = self.dtm
            heights = raw = np.asarray(h, dtype=float)
            x0, y0 = float(origin[0]), float(origin[1])
            has_grid = 1.0
        g_y, g_x = np.gradient(heights, pixel)
        params = np.zeros(TP_SIZE)
        params[[TP_GX, TP_GY, TP_X0, TP_Y0, TP_PIXEL]] = [gx, gy, x0, y0, pixel]
        params[TP_NX], params[TP_NY] = heights.shape[1], heights.shape[0]
        params[TP_HAS_GRID] = has_grid
        params[TP_RAMP_NORMAL:TP_RAMP_NORMAL + 3] = self.plane_normal
        if self.obstacle is not None:
            c, s = math.cos(self.downhill_azimuth), math.sin(self.downhill_azimuth)
            d = self.obstacle.distance
            params[TP_HAS_WALL] = 1.0
            params[TP_WALL_NORMAL:TP_WALL_NORMAL + 3] = -self.downhill  # pointing uphill towards the lander
            params[TP_WALL_POINT:TP_WALL_POINT + 3] = [d * c, d * s, -d * math.tan(self.slope)]
            params[TP_WALL_HEIGHT] = self.obstacle.height
            params[TP_BLOCK_RISE] = self.obstacle.height / math.cos(self.slope)
            params[TP_PAD_RADIUS] = pad_radius
            params[TP_BLOCK_DEPTH] = self.obstacle.depth
            params[TP_PAD_SOLE] = pad_sole
        return (params, np.ascontiguousarray(heights), np.ascontiguousarray(g_x), np.ascontiguousarray(g_y),
                np.ascontiguousarray(raw))


def _dilate(heights: np.ndarray, radius_px: float) -> np.ndarray:
    """Morphological maximum of ``heights`` over a disc of ``radius_px`` cells (0 outside the grid)."""
    span = int(math.floor(radius_px))
    if span < 1:
        return heights
    oy, ox = np.mgrid[-span:span + 1, -span:span + 1]
    disc = ox * ox + oy * oy <= radius_px * radius_px
    return ndimage.maximum_filter(heights, footprint=disc, mode="constant", cval=0.0)


@numba.njit(cache=True, inline="always")
def grid_cell(x0, y0, pixel, nx, ny, x, y):
    """Cell (i, j) and fractions (tx, ty) of (x, y) [m] on a grid of nx x ny nodes with node
    [0, 0] at (x0, y0) and spacing ``pixel``; i = -1 outside the grid."""
    fx = (x - x0) / pixel
    fy = (y - y0) / pixel
    if fx >= 0.0 and fy >= 0.0 and fx <= nx - 1 and fy <= ny - 1:
        i = min(int(fx), nx - 2)
        j = min(int(fy), ny - 2)
        return i, j, fx - i, fy - j
    return -1, -1, 0.0, 0.0


@numba.njit(cache=True, inline="always")
def bilinear(grid, i, j, tx, ty):
    """Bilinear value of ``grid`` (rows along y) in cell (i, j) at fractions (tx, ty)
    (``grid_cell``): the one interpolation of every terrain grid (heights, gradients, clearance)."""
    return ((1 - tx) * (1 - ty) * grid[j, i] + tx * (1 - ty) * grid[j, i + 1]
            + (1 - tx) * ty * grid[j + 1, i] + tx * ty * grid[j + 1, i + 1])


@numba.njit(cache=True)
def _bilinear_points(grid, x0, y0, pixel, xs, ys):
    out = np.zeros(xs.shape[0])
    for k in range(xs.shape[0]):
        i, j, tx, ty = grid_cell(x0, y0, pixel, grid.shape[1], grid.shape[0], xs[k], ys[k])
        if i >= 0:
            out[k] = bilinear(grid, i, j, tx, ty)
    return out


def _bilinear_numpy(grid, x, y):
    """``bilinear`` at the points (x, y) [m] (broadcast) of a (values, pixel, origin) grid; 0 outside."""
    values, pixel, origin = grid
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    z = _bilinear_points(np.ascontiguousarray(values, dtype=float), float(origin[0]), float(origin[1]),
                         float(pixel), x.ravel(), y.ravel())
    return z.reshape(x.shape)


@numba.njit(cache=True, inline="always")
def pad_terrain(tp, th, tgx, tgy, x, y, z):
    """(height [m], dh/dx, dh/dy) of the pad-dilated terrain (``kernel_data``) at (x, y) under a
    pad sole at height z: plane plus the bilinear grid, plus the obstacle block's top."""
    h = tp[TP_GX] * x + tp[TP_GY] * y
    hx = tp[TP_GX]
    hy = tp[TP_GY]
    if tp[TP_HAS_GRID] != 0.0:
        i, j, tx, ty = grid_cell(tp[TP_X0], tp[TP_Y0], tp[TP_PIXEL], int(tp[TP_NX]), int(tp[TP_NY]), x, y)
        if i >= 0:
            h += bilinear(th, i, j, tx, ty)
            hx += bilinear(tgx, i, j, tx, ty)
            hy += bilinear(tgy, i, j, tx, ty)
    if tp[TP_HAS_WALL] != 0.0:
        # on top of the block (its top is parallel to the ramp): a pad whose own rim (the pad
        # joint at (x, y, z + sole) as for the face, not its vertical projection (x, y, h))
        # overlaps the top between the face and the back edge, and whose sole is above half the
        # face height; lower, the face stops it (``simulate._pad_on_face``)
        past = -((x - tp[TP_WALL_POINT]) * tp[TP_WALL_NORMAL] + (y - tp[TP_WALL_POINT + 1]) * tp[TP_WALL_NORMAL + 1]
                 + (z + tp[TP_PAD_SOLE] - tp[TP_WALL_POINT + 2]) * tp[TP_WALL_NORMAL + 2])
        r_pad = tp[TP_PAD_RADIUS]
        if past > -r_pad and past < tp[TP_BLOCK_DEPTH] + r_pad and z - h > 0.5 * tp[TP_BLOCK_RISE]:
            h += tp[TP_BLOCK_RISE]
    return h, hx, hy


def plane_terrain(slope_deg: float = 0.0, downhill_azimuth: float = 0.0) -> Terrain:
    """A rigid tilted plane: slope [deg], downhill azimuth [rad]."""
    return Terrain(slope=math.radians(slope_deg), downhill_azimuth=downhill_azimuth)


def feature_terrain(feature, slope_deg: float = 0.0, downhill_azimuth: float = 0.0) -> Terrain:
    """A tilted plane carrying one feature (``PikeCrater`` / ``HalfSphereBoulder``) or a tuple of them."""
    features = tuple(feature) if isinstance(feature, (tuple, list)) else (feature,)
    return Terrain(slope=math.radians(slope_deg), downhill_azimuth=downhill_azimuth, features=features)


def dtm_terrain(heights, pixel_size: float, origin: tuple[float, float], slope_deg: float = 0.0,
                downhill_azimuth: float = 0.0) -> Terrain:
    """A gridded DTM patch: ``heights`` [m] (rows along y, columns along x) relative to a plane of
    ``slope_deg``; node [0, 0] at ``origin`` [m]; bilinear between nodes, plane outside."""
    return Terrain(slope=math.radians(slope_deg), downhill_azimuth=downhill_azimuth,
                   dtm=(np.asarray(heights, dtype=float), float(pixel_size), tuple(origin)))


@lru_cache(maxsize=64)
def terrain_for(slope_deg: float, feature_kind: str = "F", feature_size_m: float = 0.0,
                downhill_azimuth: float = 0.0) -> Terrain:
    """The terrain of an analysis case (6.4, 8.2): slope [deg], feature ``"F"`` (flat),
    ``"B"`` (half-sphere boulder of diameter ``feature_size_m``) or ``"C"`` (Pike crater of
    diameter ``feature_size_m``), centred at the origin; downhill azimuth [rad].

    The lander's offset from the feature is a touchdown condition (``x_offset``, ``y_offset``),
    not a terrain property, so one cached terrain serves every sample of a case.
    """
    if feature_kind not in FEATURE_KINDS:
        raise ValueError(f"terrain_for: unknown feature_kind {feature_kind!r}; expected one of "
                         f"{sorted(FEATURE_KINDS)}")
    cls = FEATURE_KINDS[feature_kind]
    if cls is None:
        return plane_terrain(slope_deg, downhill_azimuth)
    if not feature_size_m > 0.0:
        raise ValueError(f"terrain_for: feature_size_m must be > 0 m for feature {feature_kind!r}, "
                         f"got {feature_size_m!r}")
    return feature_terrain(cls(float(feature_size_m)), slope_deg, downhill_azimuth)
