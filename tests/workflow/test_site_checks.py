"""Impossible sites are refused at config validation, from the DTM header alone (landsafe.terrain.extent)."""

from pathlib import Path

import numpy as np
import pytest
import rasterio
from affine import Affine

from landsafe.config import ConfigError, load_config
from landsafe.terrain.extent import site_extent
from landsafe.terrain.synthetic import generate_site

MOON_SPS = ("+proj=stere +lat_0=-90 +lon_0=0 +k=1 +x_0=0 +y_0=0 +R=1737400 +units=m +no_defs")
REPO = Path(__file__).resolve().parents[2]


def tiny_dtm(path: Path, n: int = 50, pixel: float = 2.0, x0: float = 1000.0, y0: float = -2000.0) -> Path:
    """A 100 x 100 m GeoTIFF: x 1000..1100, y -2100..-2000 m."""
    with rasterio.open(path, "w", driver="GTiff", width=n, height=n, count=1, dtype="float32", crs=MOON_SPS,
                       transform=Affine(pixel, 0.0, x0, 0.0, -pixel, y0)) as dst:
        dst.write(np.zeros((1, n, n), np.float32))
    return path


def config(dtm, zone, **dispersion):
    return {"sites": {"mysite": {"dtm": str(dtm), "landing_zone": zone}},
            "dispersion": {"along_track_3sigma": 30.0, "cross_track_3sigma": 20.0, **dispersion}}


def test_a_zone_inside_the_dtm_passes(tmp_path):
    dtm = tiny_dtm(tmp_path / "dtm.tif")
    load_config(config(dtm, {"size": 80.0}), check_landers=False)
    load_config(config(dtm, {"size": 40.0, "center": [1030.0, -2070.0]}), check_landers=False)
    ext = site_extent(load_config(config(dtm, {"size": 40.0}), check_landers=False).sites["mysite"])
    assert (ext.left, ext.bottom, ext.right, ext.top, ext.pixel_size) == (1000.0, -2100.0, 1100.0, -2000.0, 2.0)


def test_a_zone_leaving_the_dtm_names_key_zone_and_bounds(tmp_path):
    dtm = tiny_dtm(tmp_path / "dtm.tif")
    with pytest.raises(ConfigError) as err:
        load_config(config(dtm, {"size": 40.0, "center": [1090.0, -2050.0]}), check_landers=False)
    msg = str(err.value)
    assert "sites.mysite.landing_zone" in msg and "x 1070.0..1110.0" in msg
    assert "x 1000.0..1100.0, y -2100.0..-2000.0" in msg and str(dtm) in msg
    with pytest.raises(ConfigError, match="sites.mysite.landing_zone.*leaves the site"):
        load_config(config(dtm, {"size": 120.0}), check_landers=False)   # larger than the DTM itself


def test_a_dispersion_far_larger_than_the_dtm_is_refused(tmp_path):
    dtm = tiny_dtm(tmp_path / "dtm.tif")
    with pytest.raises(ConfigError, match=r"dispersion.along_track_3sigma.*far larger than the site"):
        load_config(config(dtm, {"size": 40.0}, along_track_3sigma=360.0, cross_track_3sigma=240.0),
                    check_landers=False)
    # the ellipse turns with the ground track: along-track is east-west at 90 deg, 80 m wide, off by 20 m
    with pytest.warns(UserWarning, match="reaches past the edge"):
        load_config(config(dtm, {"size": 40.0}, along_track_3sigma=40.0, cross_track_3sigma=20.0,
                           ground_track_azimuth=90.0, aim_offset=[20.0, 0.0]), check_landers=False)
    with pytest.raises(ConfigError, match=r"spans x 990.0..1110.0, y -2070.0..-2030.0 m, far larger"):
        load_config(config(dtm, {"size": 40.0}, along_track_3sigma=60.0, cross_track_3sigma=20.0,
                           ground_track_azimuth=90.0), check_landers=False)


def test_missing_dtm_is_named(tmp_path):
    with pytest.raises(ConfigError, match=r"sites.mysite.dtm.*nowhere.tif does not exist"):
        load_config(config(tmp_path / "nowhere.tif", {"size": 40.0}), check_landers=False)


def test_synthetic_site_is_checked_against_its_configured_extent():
    site = {"synthetic": {"seed": 1, "size": 200.0, "pixel_size": 2.0}, "landing_zone": {"size": 100.0}}
    cfg = load_config({"sites": {"s": site}, "dispersion": {"along_track_3sigma": 60.0, "cross_track_3sigma": 40.0}},
                      check_landers=False)
    ext = site_extent(cfg.sites["s"])
    dem = generate_site(cfg.sites["s"].synthetic)          # the grid the terrain stage will make
    t = dem.rio.transform()
    assert (ext.left, ext.top, ext.right - ext.left) == (t.c, t.f, 200.0)
    far = {**site, "landing_zone": {"size": 100.0, "center": [ext.left, ext.top]}}
    with pytest.raises(ConfigError, match="sites.s.landing_zone.*the synthetic site spans"):
        load_config({"sites": {"s": far}}, check_landers=False)


def test_shipped_configs_pass():
    for name in ("config.yaml", "ci.yaml"):
        load_config(REPO / "config" / name, base_dir=REPO)
