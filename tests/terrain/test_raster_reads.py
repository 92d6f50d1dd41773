"""Every raster the terrain and assessment stages read beside their DTM goes through the raster
layer (issue 23): a raster off the DTM's grid or CRS is refused with ``check_same_grid``'s
message, naming both files."""

from __future__ import annotations

import numpy as np
import pytest
from affine import Affine

from landsafe.assessment.checks import check_assessment_outputs
from landsafe.assessment.failure_maps import MODES
from landsafe.raster import RasterGrid, check_same_grid, open_raster
from landsafe.terrain.dem import DemSource, ingest_dem, read_dem
from landsafe.terrain.stage import site_illumination
from terrain_helpers import write_geotiff

LUNAR_EQC = ('PROJCS["Moon_Equirectangular",GEOGCS["Moon",DATUM["D_Moon",SPHEROID["Moon",1737400,0]],'
             'PRIMEM["Reference_Meridian",0],UNIT["degree",0.0174532925199433]],PROJECTION["Equirectangular"],'
             'PARAMETER["standard_parallel_1",0],PARAMETER["central_meridian",0],PARAMETER["false_easting",0],'
             'PARAMETER["false_northing",0],UNIT["metre",1]]')
SHIFTED = Affine(2.0, 0.0, 1002.0, 0.0, -2.0, 5000.0)     # one pixel east of the helper's default grid


@pytest.fixture
def dem(tmp_path):
    return write_geotiff(tmp_path / "dem.tif", np.linspace(0.0, 5.0, 64).reshape(8, 8))


# (what is wrong, the layer's message)
OFF_GRID = {
    "shape": (dict(z=np.ones((7, 8))), r"q.tif is not on the grid of .*dem.tif: shape \(7, 8\) vs \(8, 8\)"),
    "origin": (dict(z=np.ones((8, 8)), transform=SHIFTED), r"q.tif is not on the grid of .*dem.tif: shape \(8, 8\) vs \(8, 8\), transform"),
    "crs": (dict(z=np.ones((8, 8)), wkt=LUNAR_EQC), r"q.tif has a different CRS than .*dem.tif"),
}


@pytest.mark.parametrize("case", OFF_GRID)
def test_read_dem_refuses_a_quality_raster_off_the_grid(tmp_path, dem, case):
    kwargs, message = OFF_GRID[case]
    q = write_geotiff(tmp_path / "q.tif", dtype="uint8", nodata=None, **kwargs)
    with pytest.raises(ValueError, match=message):
        read_dem(dem, quality=q)


@pytest.mark.parametrize("case", OFF_GRID)
def test_ingest_dem_refuses_a_quality_raster_off_the_grid(tmp_path, dem, case):
    kwargs, message = OFF_GRID[case]
    q = write_geotiff(tmp_path / "q.tif", dtype="uint8", nodata=None, **kwargs)
    with pytest.raises(ValueError, match=message):
        ingest_dem(dem, tmp_path / "out.tif", provenance={}, quality=q, quality_out=tmp_path / "qo.tif")
    assert not (tmp_path / "qo.tif").exists()


def test_quality_codes_pass_through_verbatim(tmp_path, dem):
    codes = np.arange(64, dtype="uint8").reshape(8, 8) % 3
    q = write_geotiff(tmp_path / "q.tif", codes, dtype="uint8", nodata=None)
    assert np.array_equal(read_dem(dem, quality=q).quality.values, codes)
    ingest_dem(dem, tmp_path / "out.tif", provenance={}, quality=q, quality_out=tmp_path / "qo.tif")
    back = open_raster(tmp_path / "qo.tif", raw=True)
    assert back.dtype == np.uint8 and np.array_equal(back.values, codes)


@pytest.mark.parametrize("case", OFF_GRID)
def test_site_illumination_refuses_an_image_off_the_grid(tmp_path, dem, case):
    kwargs, message = OFF_GRID[case]
    img = write_geotiff(tmp_path / "q.tif", dtype="uint8", nodata=None, **kwargs)
    site = {"dtm": str(dem), "illumination": str(img)}
    with pytest.raises(ValueError, match=message):
        site_illumination(dem, tmp_path / "i.tif", tmp_path / "h.tif", site, {}, "s")


def test_site_illumination_takes_an_8_bit_image_on_the_grid_verbatim(tmp_path, dem):
    image = (np.arange(64).reshape(8, 8) * 4).astype("uint8")
    site = {"dtm": str(dem), "illumination": str(write_geotiff(tmp_path / "img.tif", image, dtype="uint8", nodata=None))}
    site_illumination(dem, tmp_path / "i.tif", tmp_path / "h.tif", site, {}, "s")
    assert np.array_equal(open_raster(tmp_path / "i.tif", raw=True).values, image)
    site["illumination"] = str(write_geotiff(tmp_path / "f.tif", image, dtype="float32", nodata=None))
    with pytest.raises(ValueError, match="expected 8-bit"):
        site_illumination(dem, tmp_path / "i.tif", tmp_path / "h.tif", site, {}, "s")


def test_assessment_checks_report_a_map_off_the_terrain_grid(tmp_path):
    results = tmp_path / "results"
    (results / "terrain/s").mkdir(parents=True)
    (results / "assessment/s").mkdir(parents=True)
    write_geotiff(results / "terrain/s/slope.tif", np.zeros((8, 8)))
    names = [f"failure_{m}.tif" for m in MODES] + ["composite.tif", "composite_classes.tif"]
    for name in names:
        write_geotiff(results / "assessment/s" / name, np.zeros((8, 8)))
    write_geotiff(results / "assessment/s/composite.tif", np.zeros((8, 8)), transform=SHIFTED)
    write_geotiff(results / "assessment/s/failure_instability.tif", np.zeros((8, 8)), wkt=LUNAR_EQC)
    problems = [p for p in check_assessment_outputs(results, "s") if "safety.json" not in p]
    assert len(problems) == 2
    assert "composite.tif is not on the grid of" in problems[0] + problems[1]
    assert "failure_instability.tif has a different CRS than" in problems[0] + problems[1]


def test_a_block_read_dtm_compares_by_its_grid(tmp_path, dem):
    with DemSource(dem) as src:
        grid = src.grid
    assert isinstance(grid, RasterGrid) and grid.shape == (8, 8)
    check_same_grid(grid, read_dem(dem))                     # the same grid: no error
    with pytest.raises(ValueError, match="is not on the grid of"):
        check_same_grid(grid, open_raster(write_geotiff(tmp_path / "x.tif", np.ones((8, 8)), transform=SHIFTED)))
