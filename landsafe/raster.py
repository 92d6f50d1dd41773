"""The raster layer: every raster of the workflow as a labelled, CRS-aware ``xr.DataArray``.

Built on rioxarray: a raster is a 2-D DataArray (dims ``y``, ``x``, pixel-centre coordinates)
whose ``.rio.crs`` and ``.rio.transform()`` are its grid's (the CRS WKT as GDAL reports it,
never re-projected or re-encoded), with ``units`` and ``long_name`` attributes. This module owns

* building and reading rasters: :func:`as_raster`, :func:`open_raster` (a user DTM with its
  DN -> height conversion goes through ``landsafe.terrain.dem``, which builds on this);
* writing them as Cloud-Optimized GeoTIFFs (LZW, 256 px tiles, overviews), whole
  (:func:`write_raster`; :func:`write_array` for a bare array) or block by block for rasters larger than memory (:func:`raster_writer`);
* the site's landing-zone window (:func:`zone_window`, thesis 8.1) and figure extents
  (:func:`plot_extent`);
* pixel-to-cell means onto the landing-zone cell grid (:func:`cell_means`: the hazard maps of
  8.3 and the failure maps of eq. 1.3).

Every writer is atomic (``landsafe.io.atomic_output``).
"""

from __future__ import annotations

import contextlib
import math
import os
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from affine import Affine

from landsafe.io import atomic_output

__all__ = ["as_raster", "open_raster", "check_same_grid", "RasterGrid", "write_raster", "write_array", "raster_writer", "zone_centre",
           "zone_window", "plot_extent", "cell_means", "TILE"]

#: Tile edge (px) of every GeoTIFF; the overviews halve the grid until it fits one tile.
TILE = 256


def as_raster(values, *, crs_wkt: str, transform: Affine, units: str = "1", long_name: str = "",
              name: str | None = None, attrs: Mapping[str, Any] | None = None):
    """A 2-D array on the grid ``transform`` (pixel -> CRS) as a labelled DataArray with its CRS.

    The DataArray holds ``values`` itself, not a copy (copy it first to keep the two apart)."""
    import rioxarray  # noqa: F401  (registers the .rio accessor)
    import xarray as xr

    values = np.asarray(values)
    if values.ndim != 2:
        raise ValueError(f"raster {name or long_name!r}: expected a 2-D array, got shape {values.shape}")
    if not crs_wkt:
        raise ValueError(f"raster {name or long_name!r}: no CRS given (crs_wkt is empty)")
    t = transform if isinstance(transform, Affine) else Affine(*tuple(transform)[:6])
    rows, cols = values.shape
    # pixel centres, as rasterio's xy(): the same floats for every raster of one grid
    x = t.c + t.a * (np.arange(cols) + 0.5)
    y = t.f + t.e * (np.arange(rows) + 0.5)
    da = xr.DataArray(values, dims=("y", "x"), coords={"y": y, "x": x}, name=name,
                      attrs={"units": units, "long_name": long_name, **dict(attrs or {})})
    # in place: da is new, and rioxarray's default deep-copies the array twice
    return da.rio.write_crs(crs_wkt, inplace=True).rio.write_transform(t, inplace=True)


def _grid(da) -> tuple[str, Affine]:
    return da.rio.crs.to_wkt(), da.rio.transform()


def open_raster(path: str | Path, *, masked: bool = True, name: str | None = None, raw: bool = False):
    """Band 1 of a raster file as float64 DataArray (:func:`as_raster`'s layout).

    ``masked``: the declared nodata value and non-finite values become NaN (terrain rasters);
    False keeps the raw values (a probability raster, in which no value may turn into NaN).
    ``raw``: the band as stored, in its own dtype and unmasked (quality codes, 8-bit images).
    ``units`` and ``long_name`` come from the band's ``units`` tag and description.
    """
    import rioxarray

    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"raster {path} does not exist")
    src = rioxarray.open_rasterio(path, mask_and_scale=False, cache=False)
    try:
        if src.rio.crs is None:
            raise ValueError(f"{path}: the raster has no CRS; assign one (e.g. gdal_edit.py -a_srs)")
        raw_values = src.isel(band=0).values
        nodata, crs_wkt, transform = src.rio.nodata, src.rio.crs.to_wkt(), src.rio.transform()
        units, long_name = str(src.attrs.get("units", "1")), str(src.attrs.get("long_name", ""))
    finally:
        src.close()
    values = raw_values if raw else raw_values.astype(np.float64)
    if masked and not raw:
        bad = ~np.isfinite(values)
        if nodata is not None and math.isfinite(nodata):
            bad |= raw_values == nodata
        values[bad] = np.nan
    return as_raster(values, crs_wkt=crs_wkt, transform=transform, units=units, long_name=long_name,
                     name=name or path.stem, attrs={"source": str(path)})


class RasterGrid(NamedTuple):
    """The grid of a raster not held in memory (a DTM read in row blocks): what
    :func:`check_same_grid` compares."""

    source: str
    shape: tuple[int, int]
    transform: Affine
    crs_wkt: str


def _grid_parts(r) -> tuple[str, tuple[int, ...], Affine, Any]:
    """(source, shape, transform, CRS) of a DataArray of :func:`as_raster`'s layout or a :class:`RasterGrid`."""
    if isinstance(r, RasterGrid):
        from rasterio.crs import CRS

        return r.source, tuple(r.shape), r.transform, CRS.from_wkt(r.crs_wkt)
    return r.attrs.get("source", r.name), r.shape, r.rio.transform(), r.rio.crs


def _same_crs(a, b) -> bool:
    return a == b or a.to_wkt() == b.to_wkt()


def check_same_grid(ref, other) -> None:
    """Raise ValueError (naming both sources) unless ``other`` lies on the grid and CRS of ``ref``
    (each a DataArray of :func:`as_raster`'s layout or a :class:`RasterGrid`)."""
    a, ref_shape, ref_t, ref_crs = _grid_parts(ref)
    b, shape, t, crs = _grid_parts(other)
    if shape != ref_shape or not t.almost_equals(ref_t):
        raise ValueError(f"raster {b} is not on the grid of {a}: shape {shape} vs {ref_shape}, transform "
                         f"{tuple(t)[:6]} vs {tuple(ref_t)[:6]}")
    if not _same_crs(ref_crs, crs):
        raise ValueError(f"raster {b} has a different CRS than {a}")


def _resampling(dtype: str) -> str:
    """Overview resampling: the mean for measured quantities, the nearest pixel for codes and classes."""
    return "AVERAGE" if np.dtype(dtype).kind == "f" else "NEAREST"


@contextlib.contextmanager
def raster_writer(path: str | Path, *, crs_wkt: str, transform: Affine, shape: tuple[int, int],
                  provenance: Mapping[str, Any], units: str, description: str,
                  nodata: float | int | None = float("nan"), dtype: str = "float32") -> Iterator[Any]:
    """Yield an open single-band dataset of the grid for windowed writes; on success it becomes
    ``path``, a Cloud-Optimized GeoTIFF (the blocks go to a tiled GeoTIFF beside it first: GDAL
    writes a COG only as a copy, which also builds the overviews)."""
    import rasterio
    import rasterio.shutil
    from rasterio.crs import CRS

    if not crs_wkt:
        raise ValueError(f"raster {path}: no CRS given (crs_wkt is empty)")
    profile = dict(driver="GTiff", height=int(shape[0]), width=int(shape[1]), count=1, dtype=dtype,
                   crs=CRS.from_wkt(crs_wkt), transform=transform, nodata=nodata, compress="lzw", tiled=True,
                   blockxsize=TILE, blockysize=TILE)
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    blocks = target.with_name(f".{target.name}.blocks-{os.getpid()}.tif")
    try:
        with rasterio.open(blocks, "w", **profile) as dst:
            yield dst
            dst.set_band_description(1, description)
            dst.update_tags(1, units=units, description=description)
            dst.update_tags(**{k: str(v) for k, v in provenance.items()})
        with atomic_output(target) as tmp:
            rasterio.shutil.copy(blocks, tmp, driver="COG", COMPRESS="LZW", BLOCKSIZE=TILE, OVERVIEWS="AUTO",
                                 RESAMPLING=_resampling(dtype))
    finally:
        blocks.unlink(missing_ok=True)


def write_raster(path: str | Path, raster, *, provenance: Mapping[str, Any], units: str | None = None,
                 description: str | None = None, nodata: float | int | None = float("nan"),
                 dtype: str = "float32") -> None:
    """Write a DataArray of :func:`as_raster`'s layout as a single-band COG (its CRS and transform
    passed through; ``units`` / ``description`` default to its ``units`` / ``long_name``)."""
    crs_wkt, transform = _grid(raster)
    data = np.asarray(raster.values)
    with raster_writer(path, crs_wkt=crs_wkt, transform=transform, shape=data.shape, provenance=provenance,
                       units=units if units is not None else raster.attrs.get("units", "1"),
                       description=description if description is not None else raster.attrs.get("long_name", ""),
                       nodata=nodata, dtype=dtype) as dst:
        dst.write(data.astype(dtype, copy=False), 1)


def write_array(path: str | Path, array: np.ndarray, *, crs_wkt: str, transform, provenance: Mapping[str, Any],
                units: str, description: str, nodata: float | int | None = float("nan"),
                dtype: str = "float32") -> None:
    """:func:`write_raster` of a bare array on the grid ``transform`` in the CRS ``crs_wkt`` (WKT, no
    EPSG needed)."""
    write_raster(path, as_raster(array, crs_wkt=crs_wkt, transform=transform, name=Path(path).stem),
                 provenance=provenance, units=units, description=description, nodata=nodata, dtype=dtype)


def zone_centre(transform: Affine, shape: tuple[int, int], center) -> tuple[float, float]:
    """The landing zone's centre (m, CRS): ``center`` as configured, None = the raster's centre."""
    if center is not None:
        return float(center[0]), float(center[1])
    rows, cols = shape
    return transform.c + 0.5 * cols * transform.a, transform.f + 0.5 * rows * transform.e


def zone_window(transform: Affine, shape: tuple[int, int], center, size: float) -> tuple[slice, slice]:
    """(row slice, column slice) of the pixels the square landing zone of edge ``size`` (m) about
    ``center`` (CRS m; None = the raster centre) touches (thesis 8.1). A clear error if it leaves
    the raster (the config check, ``landsafe.terrain.extent``, refuses such a site first)."""
    p = abs(transform.a)
    rows, cols = shape
    cx, cy = zone_centre(transform, shape, center)
    half = 0.5 * size
    c0, c1 = int(math.floor((cx - half - transform.c) / p)), int(math.ceil((cx + half - transform.c) / p))
    r0, r1 = int(math.floor((transform.f - (cy + half)) / p)), int(math.ceil((transform.f - (cy - half)) / p))
    if c0 < 0 or r0 < 0 or c1 > cols or r1 > rows:
        raise ValueError(f"landing zone of {size} m about ({cx:.1f}, {cy:.1f}) leaves the {rows} x {cols} px raster "
                         f"(rows {r0}..{r1}, columns {c0}..{c1})")
    return slice(r0, r1), slice(c0, c1)


def plot_extent(transform: Affine, shape: tuple[int, int], window: tuple[slice, slice] | None = None,
                scale: float = 1.0) -> list[float]:
    """matplotlib ``imshow`` extent [left, right, bottom, top] of the raster (or of ``window``)
    in CRS units divided by ``scale`` (1e3: km)."""
    rs, cs = window if window is not None else (slice(None), slice(None))
    r0, c0 = rs.start or 0, cs.start or 0
    r1 = rs.stop if rs.stop is not None else shape[0]
    c1 = cs.stop if cs.stop is not None else shape[1]
    left, top = transform @ (c0, r0)
    right, bottom = transform @ (c1, r1)
    return [left / scale, right / scale, bottom / scale, top / scale]


def _apply(t: Affine, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Affine map of coordinate arrays (affine's ``*`` on tuples is deprecated)."""
    return t.a * x + t.b * y + t.c, t.d * x + t.e * y + t.f


def cell_means(values: np.ndarray, pixel_transform: Affine, cell_transform: Affine,
               cell_shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Means over a cell grid of the pixels whose centres fall inside each cell, NaN pixels left out.

    Both transforms map pixel -> CRS coordinates in one CRS. Returns ``(mean, assessed)`` of
    shape ``cell_shape``: the mean (NaN without a valid pixel) and the fraction of the cell's
    pixels with data. A cell that holds no pixel centre (smaller than a pixel) takes the pixel
    under its centre and counts as assessed when that pixel has data. (A cell holding pixel
    centres always holds the centre of the pixel under its own centre, so "no valid pixel
    centre" falls back to the same NaN.) Pixels outside the cell grid are ignored; cells outside
    the raster hold NaN and 0.
    """
    p = np.asarray(values, dtype=float)
    if p.ndim != 2:
        raise ValueError(f"raster must be 2-D, got shape {p.shape}")
    ny, nx = (int(v) for v in cell_shape)
    mean, assessed = np.full(ny * nx, np.nan), np.zeros(ny * nx)
    # Only the pixels under the cell grid matter (a 1 km zone is 4 % of a 5 km DTM): crop first.
    gx, gy = _apply(cell_transform, np.array([0.0, nx, 0.0, nx]), np.array([0.0, 0.0, ny, ny]))
    pc, pr = _apply(~pixel_transform, gx, gy)
    r0, r1 = max(0, int(np.floor(pr.min())) - 1), min(p.shape[0], int(np.ceil(pr.max())) + 1)
    c0, c1 = max(0, int(np.floor(pc.min())) - 1), min(p.shape[1], int(np.ceil(pc.max())) + 1)
    n_all = n_valid = np.zeros(ny * nx)
    if r1 > r0 and c1 > c0:
        crop = p[r0:r1, c0:c1]
        rows, cols = np.indices(crop.shape)
        x, y = _apply(pixel_transform @ Affine.translation(c0, r0), cols.ravel() + 0.5, rows.ravel() + 0.5)
        cc, cr = _apply(~cell_transform, x, y)
        cc, cr = np.floor(cc).astype(np.int64), np.floor(cr).astype(np.int64)
        inside = (cc >= 0) & (cc < nx) & (cr >= 0) & (cr < ny)
        idx = (cr * nx + cc)[inside]
        vals = crop.ravel()[inside]
        valid = np.isfinite(vals)
        n_all = np.bincount(idx, minlength=ny * nx).astype(float)
        n_valid = np.bincount(idx[valid], minlength=ny * nx).astype(float)
        total = np.bincount(idx[valid], weights=vals[valid], minlength=ny * nx)
        with np.errstate(invalid="ignore", divide="ignore"):
            mean = np.where(n_valid > 0, total / n_valid, np.nan)
            assessed = np.where(n_all > 0, n_valid / n_all, 0.0)
    empty = np.flatnonzero(n_all == 0)
    if empty.size:
        er, ec = np.divmod(empty, nx)
        ex, ey = _apply(cell_transform, ec + 0.5, er + 0.5)
        pc, pr = _apply(~pixel_transform, ex, ey)
        pc, pr = np.floor(pc).astype(np.int64), np.floor(pr).astype(np.int64)
        on = (pc >= 0) & (pc < p.shape[1]) & (pr >= 0) & (pr < p.shape[0])
        v = np.full(empty.size, np.nan)
        v[on] = p[pr[on], pc[on]]
        ok = np.isfinite(v)
        mean[empty[ok]] = v[ok]
        assessed[empty[ok]] = 1.0
    return mean.reshape(ny, nx), assessed.reshape(ny, nx)
