"""characterize(): window size, Fig. 7-11 / 7-12 verification cases, nodata, block path, bad input."""

import math

import numpy as np
import pytest
import rasterio

from landsafe.terrain.characterize import OUTPUTS, characterize, characterize_file, window_size
from landsafe.terrain.dem import read_dem
from landsafe.terrain.features import HalfSphereBoulder, PikeCrater, raster
from terrain_helpers import make_dem, write_geotiff

P = 0.25          # m, the mesh resolution of Fig. 7-10
FOOTPRINT = 2.5   # m, ~ the LEM-4C footprint the thesis matched the 2.5 m crater to (7.3)


def test_window_size_next_odd():
    assert window_size(5.6, 2.0) == 3            # RLL on the CR DTM
    assert window_size(5.5, 1.0779) == 7         # 5.10 -> 6 -> 7
    assert window_size(2.5, 0.25) == 11          # 10 -> 11
    assert window_size(4.0, 2.0) == 3            # 2 -> 3
    assert window_size(6.0, 2.0) == 3            # exactly 3
    with pytest.raises(ValueError, match="not larger than the DTM pixel"):
        window_size(1.5, 2.0)
    with pytest.raises(ValueError, match="footprint"):
        window_size(-1.0, 2.0)


def _feature_dem(feature, half=6.0):
    n = int(round(2 * half / P)) + 1
    z = raster(feature, (n, n), P, origin=(-half, -half))
    return make_dem(z, P), np.arange(n) * P - half


def test_boulder_fig_7_11():
    dem, axis = _feature_dem(HalfSphereBoulder(1.0))
    ds = characterize(dem, FOOTPRINT)
    rho = np.hypot(axis[None, :], axis[:, None])
    R, S = ds.roughness.values, ds.slope.values
    inner = rho <= 0.5 * FOOTPRINT - P             # boulder top inside the footprint circle
    assert np.all(np.abs(R[inner] - 0.5) < 0.03)  # R = 0.5 m over the zone of influence
    away = (rho > 0.5 + 0.5 * FOOTPRINT * math.sqrt(2) + P) & np.isfinite(S)  # window misses it
    assert away.sum() > 100
    assert np.all(S[away] == 0.0) and np.all(R[away] == 0.0)
    zone = rho <= 0.5 + 0.5 * FOOTPRINT
    assert np.nanmax(S[zone]) < 3.0                # slope ~ 0: the boulder is roughness, not slope
    assert ds.slope.attrs["units"] == "deg" and ds.roughness.attrs["units"] == "m"


def test_crater_fig_7_12():
    crater = PikeCrater(2.5)
    dem, axis = _feature_dem(crater)
    ds = characterize(dem, FOOTPRINT)
    rho = np.hypot(axis[None, :], axis[:, None])
    R, S = ds.roughness.values, ds.slope.values
    assert R[rho < 0.3].max() < -0.1               # inside the bowl: negative (7.3)
    rim = np.abs(rho - 0.5 * crater.diameter - 0.5 * FOOTPRINT) < P  # the rim crest at the footprint's edge
    assert np.all(R[rim] > 0.0)                    # positive on the rim
    assert 0.0 < np.nanmax(S) < 30.0               # below the 30 deg inner wall (only partly inside)
    away = (rho > crater.radius_of_influence + 0.5 * FOOTPRINT * math.sqrt(2) + P) & np.isfinite(R)
    assert away.sum() > 100 and np.all(R[away] == 0.0) and np.all(S[away] == 0.0)


def test_nodata_all_nan_no_crs_and_warning(tmp_path):
    with pytest.raises(ValueError, match="no valid height"):
        characterize(make_dem(np.full((9, 9), np.nan), 2.0), 5.6)
    with pytest.raises(ValueError, match="no CRS"):
        characterize(make_dem(np.zeros((9, 9)), 2.0, wkt=""), 5.6)
    z = np.zeros((9, 9))
    z[::3, ::3] = np.nan                            # every 3 x 3 window touches a hole
    with pytest.warns(UserWarning, match="every output is NaN"):
        ds = characterize(make_dem(z, 2.0), 5.6)
    assert np.isnan(ds.slope.values).all()
    with pytest.raises(ValueError, match="smaller than"):
        characterize(make_dem(np.zeros((2, 9)), 2.0), 5.6)


def test_outputs_carry_the_dtm_grid():
    """Every output of characterize, and the Dataset, has the DTM's CRS and transform (taken over
    from its grid mapping, or written when the DTM has none), and writes to a GeoTIFF with them."""
    from affine import Affine

    z = np.random.default_rng(4).normal(0, 0.1, (12, 15))
    dem = make_dem(z, 2.0, x0=1001.0, y0=4999.0)
    ds = characterize(dem, 5.6)
    want = Affine(2.0, 0.0, 1001.0, 0.0, -2.0, 4999.0)
    assert dem.rio.transform() == want
    for name in OUTPUTS:
        assert ds[name].rio.crs == dem.rio.crs and ds[name].rio.transform() == want, name
    assert ds.rio.crs == dem.rio.crs and ds.rio.transform() == want
    renamed = dem.rename({"spatial_ref": "crs"})
    renamed.encoding["grid_mapping"] = "crs"
    assert characterize(renamed, 5.6).roughness.rio.crs == dem.rio.crs
    bare = dem.drop_vars("spatial_ref")
    bare.encoding.pop("grid_mapping", None)
    bare = bare.rio.write_crs(dem.rio.crs).rio.write_transform(want)
    assert characterize(bare, 5.6).slope.rio.transform() == want


def test_block_path_identical_to_in_memory(tmp_path):
    rng = np.random.default_rng(2)
    z = np.cumsum(rng.normal(0, 0.4, (61, 47)), axis=0) + raster(PikeCrater(20.0, (40.0, -30.0)), (61, 47), 2.0, (0, -120))
    z[10:13, 20:24] = np.nan
    src = write_geotiff(tmp_path / "dem.tif", z.astype("float32"), pixel_size=2.0, dtype="float32")
    dem = read_dem(src)
    ref = characterize(dem, 9.0)                     # n = 5
    outs = {name: tmp_path / f"{name}.tif" for name in OUTPUTS}
    info = characterize_file(src, outs, 9.0, provenance={"case": "t"}, block_rows=7, threads=2)
    assert info["window_size"] == 5
    for name, path in outs.items():
        with rasterio.open(path) as f:
            got = f.read(1)
            assert f.crs == dem.rio.crs and f.transform == dem.rio.transform()
            assert f.tags(ns="IMAGE_STRUCTURE")["LAYOUT"] == "COG"
            assert f.tags(1)["units"] == OUTPUTS[name][0]
        assert np.array_equal(got, ref[name].values.astype("float32"), equal_nan=True), name
    assert np.isfinite(ref.slope.values).mean() > 0.7


def test_block_path_errors(tmp_path):
    src = write_geotiff(tmp_path / "nan.tif", np.full((12, 12), np.nan))
    outs = {name: tmp_path / f"{name}.tif" for name in OUTPUTS}
    with pytest.raises(ValueError, match="no valid height"):
        characterize_file(src, outs, 5.6, provenance={})
    assert not any(p.exists() for p in outs.values())  # nothing half-written left behind
    with pytest.raises(ValueError, match="no output path"):
        characterize_file(src, {}, 5.6, provenance={})
