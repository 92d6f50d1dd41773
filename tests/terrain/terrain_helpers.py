"""Helpers of the terrain tests: small georeferenced rasters."""

from pathlib import Path

import numpy as np
import xarray as xr
from affine import Affine

from landsafe.raster import as_raster
from landsafe.terrain.synthetic import SOUTH_POLAR_STEREOGRAPHIC_WKT


def make_dem(z, pixel_size, wkt=SOUTH_POLAR_STEREOGRAPHIC_WKT, x0=1000.0, y0=5000.0):
    """A raster like read_dem's, node [0, 0] at the upper-left pixel centre; ``wkt=""``: no CRS."""
    z = np.asarray(z, dtype=float)
    t = Affine(pixel_size, 0.0, x0, 0.0, -pixel_size, y0)
    if not wkt:
        return xr.DataArray(z, dims=("y", "x"), attrs={"units": "m"})
    return as_raster(z, crs_wkt=wkt, transform=t, units="m")


def write_geotiff(path, z, pixel_size=2.0, wkt=SOUTH_POLAR_STEREOGRAPHIC_WKT, transform=None, nodata=np.nan,
                  dtype="float32", scale=None, offset=None):
    import rasterio
    from rasterio.crs import CRS

    z = np.asarray(z)
    t = transform or Affine(pixel_size, 0.0, 1000.0, 0.0, -pixel_size, 5000.0)
    profile = dict(driver="GTiff", height=z.shape[0], width=z.shape[1], count=1, dtype=dtype, transform=t,
                   nodata=nodata, crs=CRS.from_wkt(wkt) if wkt else None)
    with rasterio.open(path, "w", **profile) as dst:
        dst.write(z.astype(dtype), 1)
        if scale is not None:
            dst.scales = (scale,)
            dst.offsets = (offset or 0.0,)
    return Path(path)
