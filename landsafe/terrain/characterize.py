"""Slope, roughness and their standard deviations on the lander's footprint (thesis 7.2, Fig. 7-5).

``characterize(dem, footprint_m)`` moves an n x n window, n = the next odd integer >= d_FP /
r_DTM, over the DTM and applies the robust plane fit of :mod:`landsafe.terrain.robust_plane`
(eq. 7.1-7.13) at every node. ``characterize_file`` does the same block by block with a halo
of (n - 1) / 2 rows, reading and writing GeoTIFF windows, for rasters larger than memory; both
call the same kernel on the same padded neighbourhoods, so their outputs are identical.

Outputs (on the DTM grid, NaN where the window touches nodata or leaves the raster):
``slope`` (deg, eq. 7.7), ``slope_sigma`` (deg, eq. 7.8), ``roughness`` (m, eq. 7.10; positive =
above the mean plane), ``roughness_sigma`` (m, eq. 7.13), ``n_inliers`` (eta, nodes used by the
least-squares fit of eq. 7.4).
"""

from __future__ import annotations

import math
import warnings
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import rioxarray  # noqa: F401  (registers the .rio accessor: a DTM built as a plain DataArray has it)

from landsafe.terrain.robust_plane import kernel_tables, robust_filter

__all__ = ["window_size", "characterize", "characterize_array", "characterize_file", "OUTPUTS", "DTM_REQUIREMENTS"]

#: What :func:`characterize` needs of its DTM, quoted by every refusal.
DTM_REQUIREMENTS = (
    "a DTM is a 2-D xarray.DataArray with dims ('y', 'x') carrying its CRS (.rio.crs, projected, in m), its "
    "grid (pixel-centre x / y coordinates or a transform: north-up, square pixels, the pixel size in m) and "
    "heights in m (attrs['units']); landsafe.terrain.dem.read_dem(path) reads one from a file, "
    "landsafe.raster.as_raster(values, crs_wkt=..., transform=...) builds one from an array, and "
    "da.rio.write_crs(wkt) adds the CRS to a DataArray with x / y coordinates")

_BANDS_PER_THREAD = 8   # row bands per thread of characterize_array (load balance vs. per-band set-up)

# name -> (units, long_name); slope outputs in degrees at the edge (SPEC-INDEX, 7.8).
OUTPUTS = {
    "slope": ("deg", "terrain slope of the robust mean plane (eq. 7.7)"),
    "slope_sigma": ("deg", "standard deviation of the slope (eq. 7.8, calibrated for the outlier rule)"),
    "roughness": ("m", "dominant roughness under the footprint, z - z0 at p* (eq. 7.9-7.11)"),
    "roughness_sigma": ("m", "standard deviation of the roughness (eq. 7.13, calibrated for the outlier rule)"),
    "n_inliers": ("1", "number of inlier nodes eta of the least-squares plane (eq. 7.4-7.6)"),
}


def window_size(footprint_m: float, pixel_size: float) -> int:
    """n of 7.2: the next odd natural number >= d_FP / r_DTM (at least 3 for a plane fit)."""
    d, r = float(footprint_m), float(pixel_size)
    if not (math.isfinite(d) and d > 0):
        raise ValueError(f"footprint diameter must be a positive length in m, got {footprint_m!r}")
    if not (math.isfinite(r) and r > 0):
        raise ValueError(f"DTM pixel size must be a positive length in m, got {pixel_size!r}")
    ratio = d / r
    if ratio <= 1.0 + 1e-9:
        raise ValueError(f"footprint {d} m is not larger than the DTM pixel {r} m: the footprint window "
                         "would hold a single node and no plane can be fitted; use a finer DTM")
    n = math.ceil(ratio - 1e-9)  # tolerate d / r = integer up to rounding
    return n if n % 2 == 1 else n + 1


def characterize_array(z: np.ndarray, pixel_size: float, footprint_m: float, reject_outliers: bool = True,
                       outlier_threshold: float = 1.0, halo_padded: bool = False,
                       threads: int = 1, degrees: bool = False) -> dict[str, np.ndarray]:
    """The five outputs (SI: slope in rad, roughness in m) of a 2-D height array in m.

    ``halo_padded``: ``z`` already carries (n - 1) / 2 extra rows/columns on each side (block path).
    ``degrees``: slope and slope_sigma in degrees, the edge unit of :data:`OUTPUTS` (the kernel
    scales them as it writes them, the same product as ``np.degrees``, without another pass).
    ``threads``: bands of rows run concurrently (the kernel releases the GIL); every window sees
    the same nodes whatever the split, so the outputs do not depend on it.
    """
    if int(threads) < 1:
        raise ValueError(f"terrain.threads must be >= 1, got {threads}")
    n = window_size(footprint_m, pixel_size)
    h = (n - 1) // 2
    z = np.asarray(z, dtype=np.float64)
    zpad = np.ascontiguousarray(z if halo_padded else np.pad(z, h, mode="constant", constant_values=np.nan))
    shape = (zpad.shape[0] - 2 * h, zpad.shape[1] - 2 * h)
    outs = {name: np.empty(shape) for name in OUTPUTS}
    tables = kernel_tables(n, pixel_size, footprint_m)
    angle_scale = 180.0 / math.pi if degrees else 1.0

    threaded = int(threads) > 1 and shape[0] >= 2

    def band(r0: int, r1: int) -> None:
        src, tabs, dst = zpad[r0:r1 + 2 * h], tables, [o[r0:r1] for o in outs.values()]
        if threaded:
            # private copies: the kernel counts references on the arrays it is given (views,
            # calls), and two threads counting on the same arrays contend for their cache lines
            src, tabs, dst = src.copy(), [t.copy() for t in tables], [np.empty_like(o) for o in dst]
        robust_filter(src, float(pixel_size), n, *tabs, bool(reject_outliers), float(outlier_threshold), angle_scale,
                      *dst)
        if threaded:
            for out, part in zip(outs.values(), dst):
                out[r0:r1] = part

    if not threaded:
        band(0, shape[0])
    else:
        # more bands than threads, taken as threads come free: nodata and flat areas cost less, so
        # equal static shares would leave a thread idle
        bands = np.linspace(0, shape[0], min(_BANDS_PER_THREAD * int(threads), shape[0]) + 1).round().astype(int)
        with ThreadPoolExecutor(max_workers=int(threads)) as pool:
            list(pool.map(band, bands[:-1], bands[1:]))
    return outs


def _has_grid(dem) -> bool:
    """Whether the DataArray fixes its grid: x / y coordinates, or a GeoTransform on its grid mapping
    (rioxarray falls back to a unit grid otherwise, which would give a pixel size of 1 m)."""
    if dem.rio.x_dim in dem.coords and dem.rio.y_dim in dem.coords:
        return True
    mapping = dem.encoding.get("grid_mapping", dem.attrs.get("grid_mapping", "spatial_ref"))
    return mapping in dem.coords and "GeoTransform" in dem.coords[mapping].attrs


def _check_dem(dem) -> float:
    """The pixel size (m) of a DTM that meets :data:`DTM_REQUIREMENTS`; else an error quoting them."""
    import xarray as xr
    from rioxarray.exceptions import MissingSpatialDimensionError

    from landsafe.terrain.dem import pixel_size_of

    source = dem.attrs.get("source", "DTM") if isinstance(dem, xr.DataArray) else "DTM"
    if not isinstance(dem, xr.DataArray):
        raise TypeError(f"DTM must be an xarray.DataArray, got {type(dem).__name__}: {DTM_REQUIREMENTS}")
    if dem.ndim != 2:
        raise ValueError(f"DTM must be 2-D, got dims {dem.dims}: {DTM_REQUIREMENTS}")
    try:
        dem.rio.x_dim, dem.rio.y_dim
    except MissingSpatialDimensionError:
        raise ValueError(f"DTM {source} has dims {dem.dims}, no spatial x / y dims: {DTM_REQUIREMENTS}") from None
    if dem.rio.crs is None:
        raise ValueError(f"DTM {source} has no CRS: {DTM_REQUIREMENTS}")
    if not _has_grid(dem):
        raise ValueError(f"DTM {source} has no grid (neither x / y coordinates nor a transform), so no pixel size: "
                         f"{DTM_REQUIREMENTS}")
    p = pixel_size_of(dem.rio.transform(), source)
    units = dem.attrs.get("units", "m")
    if units not in ("m", "metre", "meter", "metres", "meters"):
        raise ValueError(f"DTM {dem.attrs.get('source', '')}: heights must be in m, got units {units!r}")
    if not np.isfinite(dem.values).any():
        raise ValueError(f"DTM {dem.attrs.get('source', '')} holds no valid height (all NaN)")
    return p


def characterize(dem, footprint_m: float, reject_outliers: bool = True, outlier_threshold: float = 1.0,
                 threads: int = 1):
    """Slope/roughness Dataset of a DTM DataArray (from ``read_dem``) for footprint d_FP in m;
    ``threads`` bands of rows run concurrently (same numbers for any value).

    The DTM must meet :data:`DTM_REQUIREMENTS` (CRS, grid, heights in m); a DataArray that does
    not is refused with them. A plain ``xr.DataArray`` with x / y coordinates and a CRS written
    by ``da.rio.write_crs`` does (this module registers rioxarray's ``.rio`` accessor).
    """
    import xarray as xr

    p = _check_dem(dem)
    n = window_size(footprint_m, p)
    if min(dem.shape) < n:
        raise ValueError(f"DTM of {dem.shape[0]} x {dem.shape[1]} px is smaller than the {n} x {n} footprint window")
    outs = characterize_array(dem.values, p, footprint_m, reject_outliers, outlier_threshold, threads=threads,
                              degrees=True)
    if not np.isfinite(outs["slope"]).any():
        warnings.warn(f"no window of {n} x {n} nodes is free of nodata: every output is NaN", stacklevel=2)
    coords = {d: dem.coords[d] for d in dem.dims}
    grid = dem.encoding.get("grid_mapping", dem.attrs.get("grid_mapping"))
    grid = grid if grid in dem.coords else None
    if grid:
        # the DTM's grid mapping as it stands (CRS and transform of the same grid): writing the
        # CRS again costs ~15 ms a call in pyproj's CF conversion, whatever the raster's size
        coords[grid] = dem.coords[grid]
    data = {}
    for name, (units, long_name) in OUTPUTS.items():
        data[name] = xr.DataArray(outs[name], dims=dem.dims, coords=coords,
                                  attrs={"units": units, "long_name": long_name})
        if grid:
            data[name].encoding["grid_mapping"] = grid
    attrs = dict(footprint_m=float(footprint_m), window_size=n, pixel_size=p, outlier_rejection=int(reject_outliers),
                 outlier_threshold=float(outlier_threshold))
    ds = xr.Dataset(data, attrs=attrs)
    if grid:
        return ds
    # in place: the Dataset is new, and rioxarray's default deep-copies it (five rasters) per call
    return ds.rio.write_crs(dem.rio.crs, inplace=True).rio.write_transform(dem.rio.transform(), inplace=True)

def characterize_file(dem_path: str | Path, out_paths: dict[str, str | Path], footprint_m: float, *,
                      provenance: dict, block_rows: int = 512, reject_outliers: bool = True,
                      outlier_threshold: float = 1.0, threads: int = 1, progress=None) -> dict:
    """Block-wise ``characterize`` of a DTM file into one GeoTIFF per output (atomic, windowed writes).

    ``out_paths`` maps each name of :data:`OUTPUTS` to a file; ``threads`` blocks run concurrently
    (same numbers for any value). Returns the window size and pixel size.
    The GeoTIFFs are the raster layer's (``landsafe.raster.raster_writer``: COG, float32, NaN nodata).
    """
    import contextlib

    from rasterio.windows import Window

    from landsafe.raster import raster_writer
    from landsafe.terrain.dem import DemSource

    missing = set(OUTPUTS) - set(out_paths)
    if missing:
        raise ValueError(f"characterize_file: no output path for {sorted(missing)}")
    if block_rows < 1 or threads < 1:
        raise ValueError(f"block_rows and threads must be >= 1, got {block_rows}, {threads}")
    with DemSource(dem_path) as src, contextlib.ExitStack() as stack:
        p = src.pixel_size
        n = window_size(footprint_m, p)
        h = (n - 1) // 2
        prov = {**provenance, "footprint_m": footprint_m, "window_size": n}
        dsts = {name: stack.enter_context(raster_writer(out_paths[name], crs_wkt=src.crs_wkt, transform=src.transform,
                                                        shape=(src.height, src.width), provenance=prov, units=units,
                                                        description=long_name))
                for name, (units, long_name) in OUTPUTS.items()}

        def run(zpad):
            return characterize_array(zpad, p, footprint_m, reject_outliers, outlier_threshold, halo_padded=True,
                                      degrees=True)

        any_valid = False
        starts = list(range(0, src.height, block_rows))
        with ThreadPoolExecutor(max_workers=threads) as pool:
            # read/write stay in this thread (GDAL handles are not shared); only the kernel runs in
            # the pool, `threads` blocks at a time, so memory stays bounded
            for k in range(0, len(starts), threads):
                batch = [(r0, min(r0 + block_rows, src.height)) for r0 in starts[k:k + threads]]
                pads = [src.read_rows(r0, r1, halo=h) for r0, r1 in batch]
                any_valid = any_valid or any(bool(np.isfinite(zp).any()) for zp in pads)
                for (row0, row1), outs in zip(batch, pool.map(run, pads)):
                    for name in OUTPUTS:
                        dsts[name].write(outs[name].astype("float32"), 1, window=Window(0, row0, src.width, row1 - row0))
                    if progress is not None:
                        progress.update(row1 - row0)
        if not any_valid:
            raise ValueError(f"{src.path}: the DTM holds no valid height (all pixels are nodata)")
    return {"window_size": n, "pixel_size": p}
