"""File chain of the stage on a synthetic site: rasters + models -> maps -> Table 8-8."""

import json

import numpy as np
import pytest
import rasterio
from affine import Affine
from rasterio.crs import CRS

from landsafe.assessment.contact import contact_probability
from landsafe.assessment.failure_maps import MODES
from landsafe.assessment.plots import plot_contributions, plot_failure_maps
from landsafe.assessment.run import TERRAIN_LAYERS, build_failure_maps, build_safety, map_paths, safety_markdown
from landsafe.raster import write_array

MOON_SPS = CRS.from_proj4("+proj=stere +lat_0=-90 +lon_0=0 +k=1 +x_0=0 +y_0=0 +R=1737400 +units=m +no_defs").to_wkt()
PIX = Affine(2.0, 0.0, 1000.0, 0.0, -2.0, -2000.0)
CELL = Affine(10.0, 0.0, 1000.0, 0.0, -10.0, -2000.0)
MODELS = {
    "instability": {"kind": "cdf", "family": "lognormal", "params": {"mu": 3.3158, "sigma": 0.2081}, "slope_unit": "deg"},
    "primary_stroke": {"kind": "trend", "a": 5.4e-5, "b": 0.2369, "slope_unit": "deg"},
    "secondary_compression": {"kind": "trend", "a": 1.5e-3, "b": 0.1618, "slope_unit": "deg"},
    "secondary_tension": {"kind": "trend", "a": 7.4e-3, "b": -0.1414, "slope_unit": "deg"},
    "ground_contact": {"kind": "clearance_normal", "mean": 0.523, "std": 0.0134, "units": "m"},
}


@pytest.fixture
def site(tmp_path):
    n = 40
    slope = np.tile(np.linspace(0.0, 30.0, n), (n, 1))
    rough = np.zeros((n, n))
    rough[30:35, 0:5] = 0.6                       # a rough spot in cell (6, 0)
    slope[0:5, 0:5] = np.nan                      # a hole in cell (0, 0)
    rough[0:5, 0:5] = np.nan
    layers = {"slope": slope, "slope_sigma": np.full((n, n), 1.0), "roughness": rough,
              "roughness_sigma": np.full((n, n), 0.05), "n_inliers": np.full((n, n), 9.0)}
    paths = {}
    for name, arr in layers.items():
        paths[name] = tmp_path / f"{name}.tif"
        write_array(paths[name], arr, crs_wkt=MOON_SPS, transform=PIX, provenance={}, units="1", description=name)
    models = {}
    for mode in MODES:
        models[mode] = tmp_path / f"{mode}.json"
        models[mode].write_text(json.dumps({"group": "g", "lander": "RLL", "modes": {mode: MODELS[mode]}}))
    p0 = np.zeros((8, 8))
    p0[0, 0] = 0.25                               # lands on the hole
    p0[6, 0] = 0.25                               # lands on the rough spot
    p0[3, 7] = 0.5                                # lands on 28 deg
    p1 = np.zeros((8, 8))
    p1[3, 1] = 1.0                                # HDA: a gentle cell
    disp = {}
    for name, arr in (("p0", p0), ("p1", p1)):
        disp[name] = tmp_path / f"{name}.tif"
        write_array(disp[name], arr, crs_wkt=MOON_SPS, transform=CELL, provenance={}, units="1",
                    description=name, dtype="float64")
    return tmp_path, paths, models, disp


def _reads(cell: str, value: float) -> bool:
    """A percent cell of safety.md shows ``value`` (2 decimals; '> 99.99' / '< 0.01' near 100 / 0 %)."""
    cell = cell.strip()
    if cell == "> 99.99":
        return 0.99995 <= value < 1.0
    if cell == "< 0.01":
        return 0.0 < value < 1e-4
    return float(cell) == pytest.approx(100.0 * value, abs=0.005)


def test_chain(site):
    tmp, terrain, models, disp = site
    out = map_paths(tmp)
    res = build_failure_maps(terrain, models, out, tmp / "classes.tif", lander="RLL", confidence=0.95,
                             thresholds=[0.005, 0.01], provenance={"config_hash": "x"})
    for path in [*out.values(), tmp / "classes.tif"]:
        with rasterio.open(path) as src:
            assert src.shape == (40, 40) and src.crs == CRS.from_wkt(MOON_SPS)
            assert src.transform.almost_equals(PIX)
            data = src.read(1).astype(float)
        finite = data[np.isfinite(data)]
        assert finite.min() >= 0 and finite.max() <= 3  # classes <= 3, probabilities <= 1
    comp = res["maps"]["any"]
    assert np.isnan(comp[0:5, 0:5]).all() and np.isfinite(comp[5:, :]).all()
    assert res["summary"]["classes"]["any"][0] == pytest.approx(25 / 1600)

    rows, agg = build_safety(out, disp)
    by = {r["mode"]: r for r in rows}
    anyr = by["any"]
    assert anyr["p_nodata_p0"] == pytest.approx(0.25)
    assert anyr["p_outside_p0"] == pytest.approx(0.0)
    assert anyr["p_safe_p0"] + anyr["p_fail_p0"] + anyr["p_nodata_p0"] == pytest.approx(1.0)
    p_rough = float(contact_probability(0.6, 0.05, 0.523, 0.0134))   # the rough spot, eq. 8.7
    assert by["ground_contact"]["p_fail_p0"] == pytest.approx(0.25 * p_rough, rel=1e-5)
    assert anyr["p_safe_p1"] > anyr["p_safe_p0"] and anyr["p_nodata_p1"] == 0.0
    cells = agg["cells"]["any"]
    assert cells.p_fail[3, 7] == pytest.approx(comp[15:20, 35:40].mean())
    md = safety_markdown(rows, "test", "RLL")
    # the P_safe columns hold this site's results; the thesis's Table 8-8 only its own last column
    inst = next(line for line in md.splitlines() if line.startswith("| Instability |")).split("|")[1:-1]
    ours = by["instability"]
    # every cell "estimate / 95 % bound"; these hand-written models have no band: both are the curve
    for cell, key in ((inst[1], "p_safe_p0"), (inst[2], "p_safe_p1"), (inst[3], "p_fail_p0"), (inst[4], "p_fail_p1")):
        est, bound = cell.split("/")
        assert _reads(est, ours[key]), key
        assert ours[key.replace("_p", "_lower_p" if "safe" in key else "_upper_p", 1)] == pytest.approx(ours[key],
                                                                                                      rel=1e-12)
    assert ours["p_safe_p0"] != pytest.approx(ours["thesis_p_safe_p0"], abs=5e-5)  # not the reference


def test_plots_are_written(tmp_path):
    """Fig. 8-9 panels and the eq. 1.3 contributions from maps of the chain's shape (apart from
    test_chain, so that mutants of the chain do not pay for drawing)."""
    ramp = np.tile(np.linspace(0.0, 0.02, 40), (40, 1))
    ramp[0:5, 0:5] = np.nan
    maps = {m: ramp for m in [*MODES, "any"]}
    plot_failure_maps(maps, PIX, [0.005, 0.01], tmp_path / "maps.png", hillshade=np.ones((40, 40)), dpi=40)
    p_fail = ramp[::5, ::5]
    assessed = np.where(np.isnan(p_fail), 0.0, 1.0)
    p0 = np.full((8, 8), 1 / 64)
    plot_contributions(p_fail, assessed, {"p0": p0, "p1": p0[::-1]}, CELL, tmp_path / "contrib.png", dpi=40)
    assert (tmp_path / "maps.png").stat().st_size > 5_000 and (tmp_path / "contrib.png").stat().st_size > 5_000


def test_wrong_lander_and_crs(site):
    tmp, terrain, models, disp = site
    models["instability"].write_text(json.dumps({"group": "g", "lander": "LEM-4C",
                                                 "modes": {"instability": MODELS["instability"]}}))
    out = map_paths(tmp)
    with pytest.raises(ValueError, match="lander 'LEM-4C'"):
        build_failure_maps(terrain, models, out, tmp / "c.tif", lander="RLL", confidence=0.95,
                           thresholds=[0.005, 0.01], provenance={})
    assert set(TERRAIN_LAYERS) == set(terrain)


def test_dispersion_in_other_crs_is_refused(site):
    tmp, terrain, models, disp = site
    out = map_paths(tmp)
    build_failure_maps(terrain, models, out, tmp / "c.tif", lander="RLL", confidence=0.95,
                       thresholds=[0.005, 0.01], provenance={})
    other = CRS.from_proj4("+proj=stere +lat_0=90 +lon_0=0 +R=1737400 +units=m +no_defs").to_wkt()
    for name in ("p0", "p1"):
        write_array(disp[name], np.full((8, 8), 1 / 64), crs_wkt=other, transform=CELL, provenance={},
                    units="1", description=name, dtype="float64")
    with pytest.raises(ValueError, match="different CRS"):
        build_safety(out, disp)


def test_unfitted_mode_is_unassessed_not_safe(site):
    tmp, terrain, models, disp = site
    models["primary_stroke"].write_text(json.dumps({"group": "g", "lander": "RLL", "modes": {
        "primary_stroke": {"kind": "none", "reason": "fewer than 2 points"}}}))
    out = map_paths(tmp)
    res = build_failure_maps(terrain, models, out, tmp / "c.tif", lander="RLL", confidence=0.95,
                             thresholds=[0.005, 0.01], provenance={})
    assert res["summary"]["unfitted"] == {"primary_stroke": "fewer than 2 points"}
    assert "primary_stroke" not in res["summary"]["composite_modes"]
    rows, _ = build_safety(out, disp)
    by = {r["mode"]: r for r in rows}
    assert by["primary_stroke"]["p_safe_p1"] == 0.0 and by["primary_stroke"]["p_nodata_p1"] == 1.0
    assert by["any"]["p_nodata_p1"] == 0.0
    md = safety_markdown(rows, "t", "RLL", res["summary"]["unfitted"])
    assert "excludes unfitted primary_stroke" in md and "fewer than 2 points" in md
