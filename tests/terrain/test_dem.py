"""read_dem: GeoTIFF / PDS3 / real data, nodata, scale-offset, CRS pass-through, bad input."""

import numpy as np
import pytest
import rasterio
from affine import Affine

from landsafe.terrain.characterize import characterize
from landsafe.terrain.dem import read_dem
from landsafe.terrain.synthetic import SOUTH_POLAR_STEREOGRAPHIC_WKT
from terrain_helpers import write_geotiff


def test_geotiff_roundtrip_nodata_and_crs(tmp_path):
    z = np.arange(20.0).reshape(4, 5)
    z[1, 2] = -9999.0
    path = write_geotiff(tmp_path / "d.tif", z, pixel_size=2.0, nodata=-9999.0)
    d = read_dem(path)
    assert d.dims == ("y", "x") and d.shape == (4, 5) and d.attrs["units"] == "m"
    assert np.isnan(d.values[1, 2]) and np.nansum(d.values) == 190.0 - 7.0
    assert d.rio.crs == rasterio.crs.CRS.from_wkt(SOUTH_POLAR_STEREOGRAPHIC_WKT)
    assert "EPSG" not in d.rio.crs.to_wkt().split("UNIT")[-1]  # no authority code is invented
    assert d.rio.transform() == Affine(2.0, 0, 1000.0, 0, -2.0, 5000.0)
    assert d.x.values[0] == 1001.0 and d.y.values[0] == 4999.0   # pixel centres


def test_scale_and_offset(tmp_path):
    dn = np.array([[0, 10], [20, 30]], dtype="int16")
    d = read_dem(write_geotiff(tmp_path / "s.tif", dn, nodata=-32768, dtype="int16", scale=0.5, offset=100.0))
    assert np.array_equal(d.values, dn * 0.5 + 100.0)            # ordinary offset: applied
    d = read_dem(write_geotiff(tmp_path / "r.tif", dn, nodata=-32768, dtype="int16", scale=0.5, offset=1737400.0))
    assert np.array_equal(d.values, dn * 0.5)                    # offset = sphere radius: not applied
    assert d.attrs["offset_is_radius"] == 1


def test_quality_raster_carried_and_checked(tmp_path):
    z = np.zeros((6, 6))
    q = write_geotiff(tmp_path / "q.tif", np.full((6, 6), 2), dtype="uint8", nodata=None)
    d = read_dem(write_geotiff(tmp_path / "d.tif", z), quality=q)
    assert d.quality.shape == (6, 6) and int(d.quality.max()) == 2
    other = write_geotiff(tmp_path / "q2.tif", np.zeros((5, 6)), dtype="uint8", nodata=None)
    with pytest.raises(ValueError, match=r"raster .*q2.tif is not on the grid of .*d.tif"):
        read_dem(tmp_path / "d.tif", quality=other)


def test_bad_inputs(tmp_path):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        read_dem(tmp_path / "missing.tif")
    with pytest.raises(ValueError, match="no valid height"):
        read_dem(write_geotiff(tmp_path / "nan.tif", np.full((4, 4), np.nan)))
    with pytest.raises(ValueError, match="no CRS"):
        read_dem(write_geotiff(tmp_path / "nocrs.tif", np.zeros((4, 4)), wkt=None))
    with pytest.raises(ValueError, match="not square"):
        read_dem(write_geotiff(tmp_path / "rect.tif", np.zeros((4, 4)), transform=Affine(2.0, 0, 0, 0, -3.0, 0)))


@pytest.mark.realdata
def test_lola_pds3_label_heights(shared_data):
    for name in ("LDEM_4.LBL", "LDEM_4.IMG"):                  # the .IMG is read through its label
        d = read_dem(shared_data / name)
        assert d.shape == (720, 1440)
        assert d.attrs["pixel_size"] == pytest.approx(7580.84, rel=1e-6)
        # PROVENANCE.txt: height = DN * 0.5; min -8878.5, max 10504.0, mean -519.69 m
        assert np.nanmin(d.values) == -8878.5 and np.nanmax(d.values) == 10504.0
        assert np.nanmean(d.values) == pytest.approx(-519.69, abs=0.01)


@pytest.mark.realdata
def test_nac_dtm_characterises(shared_data):
    d = read_dem(shared_data / "moon_s85_nac_stereo_1p08m.tif")
    assert d.attrs["pixel_size"] == pytest.approx(1.0779, abs=1e-4)
    ds = characterize(d, 5.6)                                   # RLL footprint -> n = 7
    assert ds.attrs["window_size"] == 7
    assert np.isfinite(ds.slope.values).mean() > 0.95
    # PROVENANCE.txt: 10 m plane fit median 4.6 deg, p95 11.5 deg (our window is 7.5 m)
    assert 3.5 < float(np.nanmedian(ds.slope.values)) < 6.0
    assert 8.0 < float(np.nanpercentile(ds.slope.values, 95)) < 14.0
    assert np.nanmax(ds.slope_sigma.values) < 10.0 and np.nanmin(ds.n_inliers.values) >= 4


def test_isis3_cube(tmp_path):
    z = np.arange(30, dtype="float32").reshape(5, 6)
    path = tmp_path / "dtm.cub"
    with rasterio.open(path, "w", driver="ISIS3", height=5, width=6, count=1, dtype="float32",
                       crs=rasterio.crs.CRS.from_wkt(SOUTH_POLAR_STEREOGRAPHIC_WKT),
                       transform=Affine(2.0, 0, 100.0, 0, -2.0, 500.0)) as dst:
        dst.write(z, 1)
    d = read_dem(path)
    assert np.array_equal(d.values, z) and d.attrs["pixel_size"] == 2.0
    assert "Polar" in d.rio.crs.to_wkt() and d.rio.transform() == Affine(2.0, 0, 100.0, 0, -2.0, 500.0)
