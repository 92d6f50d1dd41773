"""Where a site's DTM lies, from its header alone, and the checks of a site made at config validation.

A landing zone that leaves the DTM, or a landing dispersion that cannot fit on it, makes a case
study impossible; ``load_config`` refuses it before any job runs (no pixel is read: rasterio
opens the header for bounds, CRS and pixel size; a synthetic site's grid follows from its
configuration, ``synthetic.site_grid``). Conventions as the stages that use them:

* landing zone (8.1, ``sites.<name>.landing_zone``): a square of edge ``size`` about ``center``
  (CRS metres), the DTM centre when ``center`` is null (``landsafe.raster.zone_centre``);
* initial dispersion (eq. 8.8, Table 8-7): a Gaussian about the zone centre + ``aim_offset`` with
  3-sigma semi-axes along / across the ground track, azimuth clockwise from grid north. Its
  3-sigma ellipse spans the half-widths ``sqrt((A sin a)^2 + (C cos a)^2)`` east-west and
  ``sqrt((A cos a)^2 + (C sin a)^2)`` north-south (A, C the along / cross 3-sigma).

An ellipse wider or taller than the whole DTM is refused ("far larger than the DTM": most of the
landing mass would be unassessed); one that merely reaches past the DTM's edge is a warning, its
mass beyond the edge is reported as unassessed by the safety stage.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from pathlib import Path

__all__ = ["SiteExtent", "site_extent", "check_site"]


@dataclass(frozen=True)
class SiteExtent:
    """Bounds of a DTM grid in its CRS [m] and where they come from."""

    left: float
    bottom: float
    right: float
    top: float
    pixel_size: float
    crs: str
    source: str

    @property
    def centre(self) -> tuple[float, float]:
        return 0.5 * (self.left + self.right), 0.5 * (self.bottom + self.top)

    def describe(self) -> str:
        return (f"{self.source} spans x {self.left:.1f}..{self.right:.1f}, y {self.bottom:.1f}..{self.top:.1f} m "
                f"({self.right - self.left:.0f} x {self.top - self.bottom:.0f} m at {self.pixel_size:g} m/px, {self.crs})")


def site_extent(site, base_dir: str | Path = ".") -> SiteExtent:
    """The extent of ``site`` (``SiteConfig``): its DTM's header, or the synthetic site's configured grid."""
    if site.synthetic is not None:
        from landsafe.terrain.synthetic import site_grid

        npx, x0, y0 = site_grid(site.synthetic)
        p = float(site.synthetic.pixel_size)
        return SiteExtent(x0, y0 - npx * p, x0 + npx * p, y0, p, "south polar stereographic",
                          "the synthetic site")
    from rasterio.crs import CRS

    from landsafe.terrain.dem import DemSource

    path = Path(site.dtm) if Path(site.dtm).is_absolute() else Path(base_dir) / site.dtm
    with DemSource(path) as src:
        t, p = src.transform, src.pixel_size
        crs = CRS.from_wkt(src.crs_wkt)
        name = crs.to_string() if crs.to_epsg() else (crs.to_dict().get("proj", "") or "custom CRS")
        return SiteExtent(t.c, t.f - src.height * p, t.c + src.width * p, t.f, p, f"CRS {name}", f"DTM {path}")


def _dispersion_half_widths(dispersion) -> tuple[float, float]:
    a = math.radians(dispersion.ground_track_azimuth)
    along, cross = dispersion.along_track_3sigma, dispersion.cross_track_3sigma
    return (math.hypot(along * math.sin(a), cross * math.cos(a)),
            math.hypot(along * math.cos(a), cross * math.sin(a)))


def check_site(name: str, site, dispersion=None, base_dir: str | Path = ".") -> SiteExtent:
    """Raise ValueError if the landing zone of site ``name`` leaves its DTM or the 3-sigma dispersion
    cannot fit on it; warn if the dispersion reaches past the DTM's edge. Returns the extent."""
    ext = site_extent(site, base_dir)
    zone = site.landing_zone
    cx, cy = zone.center if zone.center is not None else ext.centre
    half = 0.5 * zone.size
    if cx - half < ext.left or cx + half > ext.right or cy - half < ext.bottom or cy + half > ext.top:
        raise ValueError(
            f"config key 'sites.{name}.landing_zone': the {zone.size:g} m zone about ({cx:.1f}, {cy:.1f}) spans "
            f"x {cx - half:.1f}..{cx + half:.1f}, y {cy - half:.1f}..{cy + half:.1f} m and leaves the site: "
            f"{ext.describe()}")
    if dispersion is None:
        return ext
    hx, hy = _dispersion_half_widths(dispersion)
    ax, ay = cx + dispersion.aim_offset[0], cy + dispersion.aim_offset[1]
    what = (f"the 3-sigma landing dispersion (config keys 'dispersion.along_track_3sigma' "
            f"{dispersion.along_track_3sigma:g} m, 'dispersion.cross_track_3sigma' {dispersion.cross_track_3sigma:g} m, "
            f"'dispersion.ground_track_azimuth' {dispersion.ground_track_azimuth:g} deg) about ({ax:.1f}, {ay:.1f}) "
            f"spans x {ax - hx:.1f}..{ax + hx:.1f}, y {ay - hy:.1f}..{ay + hy:.1f} m")
    if 2 * hx > ext.right - ext.left or 2 * hy > ext.top - ext.bottom:
        raise ValueError(f"site '{name}': {what}, far larger than the site: {ext.describe()}")
    if ax - hx < ext.left or ax + hx > ext.right or ay - hy < ext.bottom or ay + hy > ext.top:
        warnings.warn(f"site '{name}': {what} and reaches past the edge of the site ({ext.describe()}); the landing "
                      f"mass beyond it is unassessed", stacklevel=2)
    return ext
