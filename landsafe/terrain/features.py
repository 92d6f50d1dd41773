"""Generic terrain features of the thesis's verification and touchdown cases (7.3, Fig. 7-9).

Two parameterised height fields on a horizontal plane, numpy-vectorised, SI units (m):

* :class:`PikeCrater` -- a simple, bowl-shaped crater after *Pike 1977* as simplified in
  Fig. 7-9 (top): total depth (rim crest to floor) 0.2 d, rim height 0.04 d above the
  surrounding plain, an outer flank that falls to the plain over 0.4 r beyond the rim crest
  (slope arctan(0.04 d / 0.4 r) = arctan(0.2) = 11.3 deg) and an inner wall at the angle of repose,
  30 deg. Reading (the figure itself is not in the text): the profile is piecewise linear in the
  radius, so the inner wall meets a flat floor of radius r - 0.2 d / tan(30 deg) = 0.154 d.
* :class:`HalfSphereBoulder` -- a boulder as a half-sphere, h/d = 0.5 (*Bernard & Golombek 2001*,
  Fig. 7-9 bottom).

Heights are relative to the undisturbed plane (z = 0); the touchdown terrain adds them to a
sloped plane. ``raster`` samples one feature (or a sum of features) at the nodes of a grid.
Import is light (numpy only): the touchdown simulator imports this module in its hot path.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

__all__ = ["PikeCrater", "HalfSphereBoulder", "raster"]

# Fig. 7-9 (top), after Pike 1977 for small simple craters (exponent of d ~ 1).
PIKE_DEPTH_RATIO = 0.2        # total depth, rim crest to floor, / diameter
PIKE_RIM_RATIO = 0.04         # rim height above the plain / diameter
PIKE_OUTER_FLANK_RATIO = 0.4  # outer flank width / crater radius (-> 11.3 deg outer slope)
PIKE_INNER_SLOPE_DEG = 30.0   # inner wall, ~ angle of repose
# Fig. 7-9 (bottom), Bernard & Golombek 2001.
BOULDER_HEIGHT_RATIO = 0.5    # height / diameter of the half-sphere


def _check_positive(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ValueError(f"{name} must be a positive finite length in m, got {value!r}")
    return value


def _center(center) -> tuple[float, float]:
    cx, cy = (float(c) for c in center)
    if not (math.isfinite(cx) and math.isfinite(cy)):
        raise ValueError(f"center must be finite (x, y) in m, got {center!r}")
    return cx, cy


@dataclass(frozen=True)
class PikeCrater:
    """Simple crater of diameter ``diameter`` (m, rim crest to rim crest) centred at ``center``.

    The shape parameters default to Fig. 7-9; a degraded crater (used by the synthetic site) is
    the same profile with ``depth_ratio`` and ``rim_ratio`` scaled down and a shallower
    ``inner_slope_deg``. The profile z(rho) of the radial distance rho, with r = d/2:

    * floor, rho <= r_f:            z = rim - depth
    * inner wall, r_f < rho <= r:   z = rim - (r - rho) tan(inner_slope)
    * outer flank, r < rho <= r_o:  z = rim (1 - (rho - r) / (outer_flank_ratio r))
    * plain, rho > r_o:             z = 0
    where rim = rim_ratio d, depth = depth_ratio d, r_f = r - depth / tan(inner_slope),
    r_o = (1 + outer_flank_ratio) r.
    """

    diameter: float
    center: tuple[float, float] = (0.0, 0.0)
    depth_ratio: float = PIKE_DEPTH_RATIO
    rim_ratio: float = PIKE_RIM_RATIO
    outer_flank_ratio: float = PIKE_OUTER_FLANK_RATIO
    inner_slope_deg: float = PIKE_INNER_SLOPE_DEG
    _r: float = field(init=False, repr=False)
    _r_floor: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        d = _check_positive("PikeCrater.diameter", self.diameter)
        object.__setattr__(self, "diameter", d)
        object.__setattr__(self, "center", _center(self.center))
        _check_positive("PikeCrater.depth_ratio", self.depth_ratio)
        _check_positive("PikeCrater.outer_flank_ratio", self.outer_flank_ratio)
        if not 0.0 <= self.rim_ratio < self.depth_ratio:
            raise ValueError(f"PikeCrater.rim_ratio must be in [0, depth_ratio={self.depth_ratio}), "
                             f"got {self.rim_ratio!r}")
        if not 0.0 < self.inner_slope_deg < 90.0:
            raise ValueError(f"PikeCrater.inner_slope_deg must be in (0, 90) deg, got {self.inner_slope_deg!r}")
        r = 0.5 * d
        r_floor = r - self.depth / math.tan(math.radians(self.inner_slope_deg))
        if r_floor < 0.0:
            raise ValueError(
                f"PikeCrater: inner wall at {self.inner_slope_deg} deg cannot reach depth "
                f"{self.depth:.3g} m within radius {r:.3g} m; raise inner_slope_deg or lower depth_ratio")
        object.__setattr__(self, "_r", r)
        object.__setattr__(self, "_r_floor", r_floor)

    @property
    def depth(self) -> float:
        """Rim crest to floor (m)."""
        return self.depth_ratio * self.diameter

    @property
    def rim_height(self) -> float:
        """Rim crest above the surrounding plain (m)."""
        return self.rim_ratio * self.diameter

    @property
    def floor_radius(self) -> float:
        """Radius of the flat floor (m)."""
        return self._r_floor

    @property
    def radius_of_influence(self) -> float:
        """Radius (m) beyond which the crater leaves the plane untouched: the outer flank's foot.

        The zone of influence of Fig. 7-7 adds the lander's footprint to it (:meth:`zone_of_influence`).
        """
        return (1.0 + self.outer_flank_ratio) * self._r

    def zone_of_influence(self, footprint_diameter: float) -> float:
        """Radius (m) of the zone in which a lander of this footprint can touch the feature (Fig. 7-7)."""
        return self.radius_of_influence + 0.5 * _check_positive("footprint_diameter", footprint_diameter)

    def _rho(self, x, y):
        dx = np.asarray(x, dtype=float) - self.center[0]
        dy = np.asarray(y, dtype=float) - self.center[1]
        return dx, dy, np.hypot(dx, dy)

    def profile(self, rho) -> np.ndarray:
        """Height z (m) at radial distance ``rho`` (m) from the centre."""
        rho = np.asarray(rho, dtype=float)
        r, rim = self._r, self.rim_height
        tan_in = math.tan(math.radians(self.inner_slope_deg))
        outer = self.outer_flank_ratio * r
        z = np.where(rho <= r, np.maximum(rim - (r - rho) * tan_in, rim - self.depth),
                     rim * (1.0 - (rho - r) / outer))
        return np.where(rho > r + outer, 0.0, z)

    def profile_slope(self, rho) -> np.ndarray:
        """dz/drho (1) at radial distance ``rho`` (m); one-sided (outer) values at the kinks."""
        rho = np.asarray(rho, dtype=float)
        r = self._r
        tan_in = math.tan(math.radians(self.inner_slope_deg))
        outer = self.outer_flank_ratio * r
        s = np.zeros_like(rho)
        s = np.where((rho > self._r_floor) & (rho <= r), tan_in, s)
        s = np.where((rho > r) & (rho <= r + outer), -self.rim_height / outer, s)
        return s

    def height(self, x, y) -> np.ndarray:
        """Height (m) above the undisturbed plane at horizontal position(s) (x, y) in m."""
        _, _, rho = self._rho(x, y)
        return self.profile(rho)

    def gradient(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """(dz/dx, dz/dy) (1) at (x, y) in m; zero at the centre (flat floor)."""
        dx, dy, rho = self._rho(x, y)
        s = self.profile_slope(rho)
        with np.errstate(invalid="ignore", divide="ignore"):
            ux = np.where(rho > 0.0, dx / rho, 0.0)
            uy = np.where(rho > 0.0, dy / rho, 0.0)
        return s * ux, s * uy


# A half-sphere's wall is vertical at its foot; the gradient is capped there so that contact
# normals stay finite (|grad| <= 1 / BOULDER_GRADIENT_FLOOR, i.e. 89.99994 deg).
BOULDER_GRADIENT_FLOOR = 1e-6


@dataclass(frozen=True)
class HalfSphereBoulder:
    """Half-sphere boulder of diameter ``diameter`` (m) resting at ``center``; height d/2 (Fig. 7-9)."""

    diameter: float
    center: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "diameter", _check_positive("HalfSphereBoulder.diameter", self.diameter))
        object.__setattr__(self, "center", _center(self.center))

    @property
    def height_max(self) -> float:
        """Boulder height h = 0.5 d (m)."""
        return BOULDER_HEIGHT_RATIO * self.diameter

    @property
    def radius_of_influence(self) -> float:
        """Radius (m) of the boulder's base; the plane is untouched beyond it."""
        return 0.5 * self.diameter

    def zone_of_influence(self, footprint_diameter: float) -> float:
        """Radius (m) of the zone in which a lander of this footprint can touch the boulder (Fig. 7-7)."""
        return self.radius_of_influence + 0.5 * _check_positive("footprint_diameter", footprint_diameter)

    def height(self, x, y) -> np.ndarray:
        """Height (m) above the plane at (x, y) in m: sqrt(a^2 - rho^2) inside the base, else 0."""
        dx = np.asarray(x, dtype=float) - self.center[0]
        dy = np.asarray(y, dtype=float) - self.center[1]
        a = self.radius_of_influence
        return np.sqrt(np.maximum(a * a - dx * dx - dy * dy, 0.0))

    def gradient(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """(dz/dx, dz/dy) (1) = -(dx, dy) / z inside the base (capped at the foot), 0 outside."""
        dx = np.asarray(x, dtype=float) - self.center[0]
        dy = np.asarray(y, dtype=float) - self.center[1]
        a = self.radius_of_influence
        inside = dx * dx + dy * dy < a * a
        z = np.maximum(np.sqrt(np.maximum(a * a - dx * dx - dy * dy, 0.0)), BOULDER_GRADIENT_FLOOR * a)
        return np.where(inside, -dx / z, 0.0), np.where(inside, -dy / z, 0.0)


def raster(feature, shape: tuple[int, int], pixel_size: float, origin: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Heights (m) of ``feature`` (one feature or an iterable of them, summed) at grid nodes.

    Node [i, j] lies at x = origin[0] + j * pixel_size, y = origin[1] + i * pixel_size (m): the
    column index runs along x and the row index along y, and ``origin`` is the position of node
    [0, 0]. For a north-up GeoTIFF pass the upper-left pixel centre and a negative y step via
    ``origin`` and flip rows, or simply centre the feature so the raster is symmetric.
    """
    rows, cols = (int(s) for s in shape)
    if rows <= 0 or cols <= 0:
        raise ValueError(f"raster shape must be two positive integers, got {shape!r}")
    p = _check_positive("pixel_size", pixel_size)
    features = list(feature) if isinstance(feature, Iterable) else [feature]
    x = float(origin[0]) + p * np.arange(cols)
    y = float(origin[1]) + p * np.arange(rows)
    xx, yy = np.meshgrid(x, y)
    z = np.zeros((rows, cols))
    for f in features:
        z += f.height(xx, yy)
    return z
