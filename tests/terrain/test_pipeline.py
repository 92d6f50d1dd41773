"""The terrain stage's workflow steps end to end on a small synthetic site and on a user GeoTIFF."""

import numpy as np
import pytest
import rasterio

from landsafe.io import read_table
from landsafe.terrain.characterize import OUTPUTS, characterize
from landsafe.terrain.dem import read_dem
from landsafe.terrain.stage import (characterize_site, prepare_synthetic_site, prepare_user_site,
                                    site_illumination, site_statistics)
from landsafe.raster import zone_window

CONFIG = {"run": {"case_study": "t", "seed": 1}}
SITE = {"synthetic": {"size": 400.0, "crater_max_diameter": 80.0, "seed": 3}, "landing_zone": {"size": 200.0}}
TERRAIN = {"footprint": 5.6, "block_rows": 50}


def _run(tmp_path, site, prepare):
    base = tmp_path / "t"
    dem, quality = base / "dem.tif", base / "quality.tif"
    prepare(site, dem, quality, CONFIG, "t")
    outs = {name: base / f"{name}.tif" for name in OUTPUTS}
    info = characterize_site(dem, outs, TERRAIN, None, CONFIG, "t")
    rows = site_statistics(outs, base / "statistics.csv", base / "maps.png", base / "dist.png", site, TERRAIN, CONFIG, "t")
    site_illumination(dem, base / "illumination.tif", base / "hillshade.tif", site, CONFIG, "t")
    return base, info, rows


def test_synthetic_site_pipeline(tmp_path):
    base, info, rows = _run(tmp_path, SITE, prepare_synthetic_site)
    assert info["window_size"] == 3
    table = read_table(base / "statistics.csv")
    assert {(r["quantity"], r["region"]) for r in table} == {(q, g) for q in OUTPUTS for g in ("site", "landing_zone")}
    slope = next(r for r in rows if r["quantity"] == "slope" and r["region"] == "site")
    assert 0 < slope["p50"] < slope["p90"] < 60 and slope["units"] == "deg"
    with rasterio.open(base / "illumination.tif") as f:
        assert f.dtypes[0] == "uint8" and f.crs is not None and f.nodata is None
    with rasterio.open(base / "dem.tif") as d, rasterio.open(base / "slope.tif") as s:
        assert d.transform == s.transform and d.crs == s.crs
    slope = read_dem(base / "slope.tif")              # how the other stages read the rasters
    assert slope.attrs["units"] == "deg" and np.nanmax(slope.values) < 90
    with pytest.raises(ValueError, match="must be in m"):
        characterize(slope, 5.6)
    assert (base / "maps.png").stat().st_size > 10_000 and (base / "dist.png").stat().st_size > 10_000


def test_user_geotiff_site(tmp_path):
    from terrain_helpers import write_geotiff

    rng = np.random.default_rng(0)
    z = np.cumsum(rng.normal(0, 0.2, (150, 150)), axis=1) - 1000.0
    z[:5, :5] = -32768
    dtm = write_geotiff(tmp_path / "user.tif", z.astype("float32"), pixel_size=1.0, nodata=-32768)
    site = {"dtm": str(dtm), "landing_zone": {"size": 100.0}}
    base, info, rows = _run(tmp_path, site, prepare_user_site)
    assert info["window_size"] == 7                  # 5.6 m on 1 m pixels
    with rasterio.open(base / "dem.tif") as d, rasterio.open(base / "quality.tif") as q:
        heights = d.read(1)
        assert np.isnan(heights[:5, :5]).all() and np.allclose(heights[5:, 5:], z[5:, 5:].astype("float32"))
        assert (q.read(1)[:5, :5] == 0).all() and (q.read(1)[5:, 5:] == 2).all()


def test_landing_zone_outside_raster():
    from affine import Affine
    with pytest.raises(ValueError, match="landing zone"):
        zone_window(Affine(2.0, 0, 0, 0, -2.0, 0), (100, 100), None, 500.0)
    rs, cs = zone_window(Affine(2.0, 0, 0, 0, -2.0, 0), (100, 100), None, 100.0)
    assert (rs.start, rs.stop, cs.start, cs.stop) == (25, 75, 25, 75)


def test_rule_helpers():
    import re
    from types import SimpleNamespace

    from landsafe.terrain.targets import site_constraint, terrain_targets, user_illumination, user_site_files

    config = {"sites": {"a.b": {"dtm": "x.tif", "quality": "q.tif"}, "syn": {"synthetic": {}}}}
    targets = terrain_targets(config)
    assert len(targets) == 2 * 12 and "results/terrain/a.b/slope.tif" in targets
    assert re.fullmatch(site_constraint(config, "dtm"), "a.b") and not re.fullmatch(site_constraint(config, "dtm"), "axb")
    assert not re.fullmatch(site_constraint({"sites": {}}, "dtm"), "syn")
    assert user_site_files(config, SimpleNamespace(site="a.b")) == ["x.tif", "q.tif"]
    assert user_illumination(config, SimpleNamespace(site="syn")) == []
