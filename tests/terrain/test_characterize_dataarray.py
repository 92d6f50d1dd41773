"""``characterize`` on a DTM built as a plain ``xr.DataArray`` (as the docs' examples once did):
the public API registers rioxarray's accessor itself, and a DataArray that lacks the CRS, the
grid or the spatial dims is refused with what a DTM must carry (issue 23)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from landsafe.terrain.characterize import DTM_REQUIREMENTS, characterize
from landsafe.terrain.synthetic import SOUTH_POLAR_STEREOGRAPHIC_WKT as WKT

GRADIENT = 0.1      # m/m: z = 0.1 x, a plane of slope atan(0.1) = 5.7106 deg (eq. 7.7)


def _plain(n=24, p=2.0, coords=True, dims=("y", "x")):
    x = (np.arange(n) + 0.5) * p
    z = np.tile(GRADIENT * x, (n, 1))
    return xr.DataArray(z, dims=dims, coords={dims[0]: -x, dims[1]: x} if coords else None, attrs={"units": "m"})


def test_a_plain_dataarray_with_a_crs_works_in_a_fresh_interpreter():
    """No rioxarray import of the caller's: importing the public API registers ``.rio``."""
    code = f"""
import json, numpy as np, xarray as xr
from landsafe.terrain.characterize import characterize
n, p = 24, 2.0
x = (np.arange(n) + 0.5) * p
da = xr.DataArray(np.tile({GRADIENT} * x, (n, 1)), dims=("y", "x"), coords={{"y": -x, "x": x}}, attrs={{"units": "m"}})
ds = characterize(da.rio.write_crs({WKT!r}), 5.6)
s = ds.slope.values
print(json.dumps([float(np.nanmin(s)), float(np.nanmax(s)), int(np.isfinite(s).sum()), float(ds.attrs["pixel_size"])]))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    lo, hi, finite, pixel = json.loads(out.stdout.strip().splitlines()[-1])
    expected = np.degrees(np.arctan(GRADIENT))
    assert lo == pytest.approx(expected, abs=1e-9) and hi == pytest.approx(expected, abs=1e-9)
    assert finite == 22 * 22 and pixel == 2.0      # n = 3: the one-pixel rim touches the raster edge


def test_the_plain_dataarray_gives_the_raster_layers_numbers():
    from landsafe.raster import as_raster

    da = _plain().rio.write_crs(WKT)
    layer = as_raster(da.values, crs_wkt=WKT, transform=da.rio.transform(), units="m")
    a, b = characterize(da, 5.6), characterize(layer, 5.6)
    for name in a.data_vars:
        assert np.array_equal(a[name].values, b[name].values, equal_nan=True), name


@pytest.mark.parametrize("dem, error, message", [
    (_plain(), ValueError, "has no CRS"),
    (_plain(coords=False).rio.write_crs(WKT), ValueError, "has no grid"),
    (_plain(dims=("row", "col")), ValueError, r"has dims \('row', 'col'\), no spatial x / y dims"),
    (xr.DataArray(np.zeros((2, 4, 4)), dims=("band", "y", "x")), ValueError, "must be 2-D"),
    (np.zeros((8, 8)), TypeError, "must be an xarray.DataArray, got ndarray"),
], ids=["no CRS", "no grid", "no spatial dims", "3-D", "ndarray"])
def test_a_dtm_lacking_what_it_must_carry_is_refused_with_the_requirements(dem, error, message):
    with pytest.raises(error, match=message) as info:
        characterize(dem, 5.6)
    assert DTM_REQUIREMENTS in str(info.value)
    assert "rio.crs" in DTM_REQUIREMENTS and "square pixels" in DTM_REQUIREMENTS and "in m" in DTM_REQUIREMENTS
