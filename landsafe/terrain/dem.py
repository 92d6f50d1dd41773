"""Reading DTMs (any GDAL raster: GeoTIFF, PDS3 .IMG via its .LBL, ISIS cubes) into xarray.

``read_dem`` returns heights in metres as a float64 raster of the raster layer
(``landsafe.raster.as_raster``: dims ``y``, ``x``, pixel-centre coordinates, ``.rio.crs`` the CRS
WKT as GDAL reports it, never re-projected or re-encoded, ``.rio.transform()``, ``units = "m"``).
``DemSource`` reads the same heights in row blocks (rasters larger than memory). Conventions:

* nodata (declared value or non-finite) -> NaN;
* scale/offset: height = DN * scale + offset (GDAL semantics), except when the offset equals the
  reference-sphere radius of the raster's own CRS: then it turns a height into a planetary radius
  (the LOLA GDR labels, "PLANETARY_RADIUS = DN * SCALING_FACTOR + OFFSET"), and only the scale is
  applied;
* pixels must be square and the grid unrotated (the moving window of 7.2 is a square in metres);
* an optional quality raster on the same grid (Fig. 8-4: image-matched / interpolated / no data)
  is attached as the coordinate ``quality`` and travels with the heights.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

__all__ = ["read_dem", "ingest_dem", "DemSource", "pixel_size_of", "QUALITY_NODATA", "QUALITY_INTERPOLATED", "QUALITY_MATCHED",
           "QUALITY_MEANINGS"]

# Quality codes of Fig. 8-4, used by the synthetic site; a user quality raster is carried verbatim.
QUALITY_NODATA = 0
QUALITY_INTERPOLATED = 1
QUALITY_MATCHED = 2
QUALITY_MEANINGS = "no_data interpolated image_matched"

_RADIUS_RE = re.compile(r'(?:SPHEROID|ELLIPSOID)\[\s*"[^"]*"\s*,\s*([0-9.eE+]+)')


def _resolve(path: str | Path) -> Path:
    """A PDS3 .IMG with a detached label is opened through the label."""
    p = Path(path)
    if not p.exists():
        raise FileNotFoundError(f"DTM file {p} does not exist")
    if p.suffix.lower() == ".img":
        for suffix in (".LBL", ".lbl"):
            label = p.with_suffix(suffix)
            if label.exists():
                return label
    return p


def pixel_size_of(transform, path: str | Path = "raster") -> float:
    """Pixel size (m) of an unrotated grid with square pixels; a clear error otherwise."""
    a, b, _, d, e, _ = tuple(transform)[:6]
    if b != 0.0 or d != 0.0:
        raise ValueError(f"{path}: rotated/sheared grids are not supported (transform {tuple(transform)[:6]})")
    if not math.isclose(abs(a), abs(e), rel_tol=1e-9):
        raise ValueError(f"{path}: pixels are not square ({abs(a)!r} x {abs(e)!r} CRS units); "
                         "resample the DTM to square pixels first (e.g. gdalwarp -tr R R)")
    if a <= 0 or e >= 0:
        raise ValueError(f"{path}: expected a north-up grid (x step > 0, y step < 0), got {a!r}, {e!r}")
    return abs(a)


class DemSource:
    """An open DTM: CRS, transform and the DN -> height conversion, readable in row windows."""

    def __init__(self, path: str | Path):
        import rasterio

        self.path = _resolve(path)
        self._ds = rasterio.open(self.path)
        ds = self._ds
        if ds.crs is None:
            ds.close()
            raise ValueError(f"{self.path}: the DTM has no CRS; assign one (e.g. gdal_edit.py -a_srs) "
                             "so that slopes are measured in metres")
        self.crs_wkt = ds.crs.to_wkt()
        self.transform = ds.transform
        self.pixel_size = pixel_size_of(ds.transform, self.path)
        self.height, self.width = ds.height, ds.width
        self.nodata = ds.nodata
        self.scale = float(ds.scales[0] if ds.scales[0] is not None else 1.0)
        offset = float(ds.offsets[0] if ds.offsets[0] is not None else 0.0)
        radius = _sphere_radius(self.crs_wkt)
        self.offset_is_radius = radius is not None and offset != 0.0 and abs(offset - radius) < 1.0
        self.offset = 0.0 if self.offset_is_radius else offset
        self.driver = ds.driver
        # landsafe rasters carry their unit in the band tags (slope.tif: deg); a DTM is in m
        self.units = ds.tags(1).get("units", "m")
        self.description = ds.descriptions[0] or "terrain height"

    @property
    def grid(self):
        """The DTM's grid (``landsafe.raster.RasterGrid``), what ``check_same_grid`` compares."""
        from landsafe.raster import RasterGrid

        return RasterGrid(str(self.path), (self.height, self.width), self.transform, self.crs_wkt)

    def close(self) -> None:
        self._ds.close()

    def __enter__(self) -> "DemSource":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _convert(self, dn: np.ndarray) -> np.ndarray:
        z = dn.astype(np.float64)
        bad = ~np.isfinite(z)
        if self.nodata is not None and math.isfinite(self.nodata):
            bad |= dn == self.nodata
        z = z * self.scale + self.offset
        z[bad] = np.nan
        return z

    def read_rows(self, row0: int, row1: int, halo: int = 0) -> np.ndarray:
        """Heights (m) of rows [row0 - halo, row1 + halo), all columns padded by ``halo``; NaN outside."""
        from rasterio.windows import Window

        out = np.full((row1 - row0 + 2 * halo, self.width + 2 * halo), np.nan)
        r0, r1 = max(row0 - halo, 0), min(row1 + halo, self.height)
        if r1 > r0:
            dn = self._ds.read(1, window=Window(0, r0, self.width, r1 - r0))
            out[r0 - (row0 - halo):r1 - (row0 - halo), halo:halo + self.width] = self._convert(dn)
        return out


def _sphere_radius(wkt: str) -> float | None:
    m = _RADIUS_RE.search(wkt)
    return float(m.group(1)) if m else None


def read_dem(path: str | Path, quality: str | Path | None = None):
    """Heights (m) of a DTM as a raster of ``landsafe.raster`` (CRS and transform on ``.rio``).

    Also reads the workflow's other single-band rasters (slope.tif ...): ``units`` and
    ``long_name`` then come from the band's ``units`` tag and description.

    ``quality``: optional raster on the same grid (codes kept verbatim), attached as the
    coordinate ``quality``. Errors name the file: missing CRS, non-square pixels, rotated grid,
    a quality raster on another grid, a DTM without a single valid height.
    """
    from landsafe.raster import as_raster

    with DemSource(path) as src:
        z = src.read_rows(0, src.height)
        if not np.isfinite(z).any():
            raise ValueError(f"{src.path}: the DTM holds no valid height (all pixels are nodata)")
        attrs = {"pixel_size": src.pixel_size, "source": str(src.path), "scale": src.scale, "offset": src.offset,
                 "offset_is_radius": int(src.offset_is_radius)}
        da = as_raster(z, crs_wkt=src.crs_wkt, transform=src.transform, units=src.units, long_name=src.description,
                       name="height", attrs=attrs)
    if quality is not None:
        da = da.assign_coords(quality=(("y", "x"), _read_quality(quality, da)))
    return da


def _read_quality(path: str | Path, dem) -> np.ndarray:
    """The codes of the quality raster ``path``, refused unless it lies on the grid and CRS of
    ``dem`` (a DataArray or a ``RasterGrid``)."""
    from landsafe.raster import check_same_grid, open_raster

    quality = open_raster(_resolve(path), raw=True)
    check_same_grid(dem, quality)
    return quality.values


def ingest_dem(path: str | Path, out_path: str | Path, *, provenance: dict, quality: str | Path | None = None,
               quality_out: str | Path | None = None, block_rows: int = 1024) -> dict:
    """Write a user DTM as the workflow's ``dem.tif``: heights in m (float32, NaN nodata), same CRS/grid.

    Block by block (rasters larger than memory). The quality raster, if given, is checked against
    the grid and copied to ``quality_out`` (uint8). Returns the grid's shape and pixel size.
    """
    from rasterio.windows import Window

    from landsafe.raster import raster_writer

    prov = {k: str(v) for k, v in provenance.items()}
    with DemSource(path) as src:
        grid = dict(crs_wkt=src.crs_wkt, transform=src.transform, shape=(src.height, src.width))
        any_valid = False
        with raster_writer(out_path, **grid, units="m", description="terrain height",
                           provenance={**prov, "source": str(src.path), "scale_applied": str(src.scale),
                                       "offset_applied": str(src.offset)}) as dst:
            for row0 in range(0, src.height, block_rows):
                row1 = min(row0 + block_rows, src.height)
                z = src.read_rows(row0, row1)
                any_valid = any_valid or bool(np.isfinite(z).any())
                dst.write(z.astype("float32"), 1, window=Window(0, row0, src.width, row1 - row0))
            if not any_valid:
                raise ValueError(f"{src.path}: the DTM holds no valid height (all pixels are nodata)")
        if quality is not None:
            codes = _read_quality(quality, src.grid)
            with raster_writer(quality_out, **grid, units="1", description="DTM quality code", nodata=None,
                               dtype="uint8", provenance=prov) as dst:
                dst.write(codes.astype("uint8"), 1)
                dst.update_tags(1, meanings=QUALITY_MEANINGS)
        return {"shape": (src.height, src.width), "pixel_size": src.pixel_size}
