"""The raster layer (landsafe.raster): COG round trip, masking, the landing-zone window, cell means."""

from __future__ import annotations

import numpy as np
import pytest
from affine import Affine

from landsafe.raster import (as_raster, cell_means, check_same_grid, open_raster, plot_extent, write_raster,
                             zone_centre, zone_window)
from landsafe.terrain.synthetic import SOUTH_POLAR_STEREOGRAPHIC_WKT as WKT

T = Affine(2.0, 0.0, -11836.0, 0.0, -2.0, -11988.0)


def test_cog_round_trip_keeps_values_grid_crs_and_labels(tmp_path):
    import rasterio
    from rasterio.crs import CRS

    values = np.random.default_rng(1).normal(5.0, 2.0, (600, 520))
    values[3, 4] = np.nan
    write_raster(tmp_path / "s.tif", as_raster(values, crs_wkt=WKT, transform=T, units="deg", long_name="slope"),
                 provenance={"config_hash": "abc"})
    with rasterio.open(tmp_path / "s.tif") as src:
        assert src.tags(ns="IMAGE_STRUCTURE")["LAYOUT"] == "COG"
        assert src.overviews(1) == [2, 4]                   # 600 px halved until it fits a 256 px tile
        assert src.block_shapes[0] == (256, 256) and src.profile["compress"] == "lzw"
        assert src.crs == CRS.from_wkt(WKT) and src.transform == T
        assert src.tags(1) == {"units": "deg", "description": "slope"} and src.tags()["config_hash"] == "abc"
    back = open_raster(tmp_path / "s.tif")
    assert np.array_equal(back.values, values.astype("float32").astype(float), equal_nan=True)
    assert back.rio.transform() == T and back.rio.crs == CRS.from_wkt(WKT)
    assert back.attrs["units"] == "deg" and back.attrs["long_name"] == "slope"
    assert back.x.values[0] == T.c + 1.0 and back.y.values[0] == T.f - 1.0      # pixel centres
    assert list((tmp_path).iterdir()) == [tmp_path / "s.tif"]                     # no block file left


def test_declared_nodata_masked_unless_raw_is_asked_for(tmp_path):
    codes = np.array([[0, 3], [255, 7]], dtype="uint8")
    write_raster(tmp_path / "q.tif", as_raster(codes, crs_wkt=WKT, transform=T), provenance={}, nodata=0,
                 dtype="uint8")
    masked, raw = open_raster(tmp_path / "q.tif"), open_raster(tmp_path / "q.tif", masked=False)
    assert np.isnan(masked.values[0, 0]) and masked.values[1, 0] == 255.0
    assert raw.values[0, 0] == 0.0 and raw.dtype == np.float64


def test_a_failed_write_leaves_no_file(tmp_path):
    from landsafe.raster import raster_writer

    with pytest.raises(RuntimeError):
        with raster_writer(tmp_path / "x.tif", crs_wkt=WKT, transform=T, shape=(4, 4), provenance={}, units="m",
                           description="x"):
            raise RuntimeError("kernel failed")
    assert list(tmp_path.iterdir()) == []


def test_other_grid_or_crs_is_named(tmp_path):
    ref = as_raster(np.zeros((4, 4)), crs_wkt=WKT, transform=T, name="slope")
    with pytest.raises(ValueError, match="not on the grid of slope"):
        check_same_grid(ref, as_raster(np.zeros((4, 4)), crs_wkt=WKT, transform=T * Affine.translation(1, 0)))
    with pytest.raises(ValueError, match="different CRS"):
        check_same_grid(ref, as_raster(np.zeros((4, 4)), crs_wkt="EPSG:32633", transform=T))
    with pytest.raises(ValueError, match="no CRS"):
        as_raster(np.zeros((4, 4)), crs_wkt="", transform=T)


def test_zone_window_and_extent_cover_the_zone_exactly():
    t = Affine(2.0, 0.0, 1000.0, 0.0, -2.0, 2000.0)              # x 1000..1200, y 1800..2000
    assert zone_centre(t, (100, 100), None) == (1100.0, 1900.0)
    rows, cols = zone_window(t, (100, 100), None, 40.0)
    assert (rows, cols) == (slice(40, 60), slice(40, 60))
    assert plot_extent(t, (100, 100), (rows, cols)) == [1080.0, 1120.0, 1880.0, 1920.0]
    assert plot_extent(t, (100, 100), scale=1e3) == [1.0, 1.2, 1.8, 2.0]
    assert zone_window(t, (100, 100), (1011.0, 1989.0), 3.0) == (slice(4, 7), slice(4, 7))   # partly covered px
    with pytest.raises(ValueError, match="leaves the 100 x 100 px raster"):
        zone_window(t, (100, 100), (1005.0, 1900.0), 40.0)


def test_cell_means_are_the_means_of_the_pixel_centres_inside():
    pix = Affine(1.0, 0.0, 0.0, 0.0, -1.0, 4.0)                  # 4 x 4 px of 1 m
    cells = Affine(2.0, 0.0, 0.0, 0.0, -2.0, 4.0)                # 2 x 2 cells of 2 m
    v = np.arange(16.0).reshape(4, 4)
    v[0, 0] = np.nan
    mean, assessed = cell_means(v, pix, cells, (2, 2))
    np.testing.assert_allclose(mean, [[(1 + 4 + 5) / 3, (2 + 3 + 6 + 7) / 4], [(8 + 9 + 12 + 13) / 4, 12.5]])
    np.testing.assert_allclose(assessed, [[0.75, 1.0], [1.0, 1.0]])
    v[:2, :2] = np.nan                                           # a cell with pixel centres, none valid
    m, a = cell_means(v, pix, cells, (2, 2))
    assert np.isnan(m[0, 0]) and a[0, 0] == 0.0
    fine = Affine(0.2, 0.0, 0.1, 0.0, -0.2, 3.9)                 # 0.2 m cells, no pixel centre inside any
    m, a = cell_means(np.arange(16.0).reshape(4, 4) + 1.0, pix, fine, (2, 2))
    np.testing.assert_array_equal(m, 1.0)                        # all take pixel [0, 0], under their centres
    np.testing.assert_array_equal(a, 1.0)
    with pytest.raises(ValueError, match="2-D"):
        cell_means(v.ravel(), pix, cells, (2, 2))


def test_as_raster_wraps_without_copying():
    """The raster layer holds the caller's array (no deep copies of large rasters) with its grid."""
    values = np.arange(12.0).reshape(3, 4)
    da = as_raster(values, crs_wkt=WKT, transform=T)
    assert np.shares_memory(da.values, values) and da.rio.transform() == T and da.rio.crs == WKT
