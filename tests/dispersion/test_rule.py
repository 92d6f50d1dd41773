"""The `dispersion` rule on synthetic terrain rasters, through Snakemake."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import rasterio
from affine import Affine

from landsafe.dispersion.config import DispersionConfig
from landsafe.io import read_table
from landsafe.raster import write_array

REPO = Path(__file__).resolve().parents[2]
WKT = ('PROJCS["Moon_South_Pole_Stereographic",GEOGCS["Moon",DATUM["D_Moon",SPHEROID["Moon",1737400,0]],'
       'PRIMEM["Reference_Meridian",0],UNIT["degree",0.0174532925199433]],PROJECTION["Polar_Stereographic"],'
       'PARAMETER["latitude_of_origin",-90],PARAMETER["central_meridian",0],PARAMETER["false_easting",0],'
       'PARAMETER["false_northing",0],UNIT["metre",1]]')


def synthetic_terrain(folder: Path) -> None:
    """A 600 x 600 m site at 2 m: a steep dark west half, a flat lit east half."""
    n = 300
    x = (np.arange(n) + 0.5) * 2.0
    east = np.broadcast_to(x[None, :] > 300.0, (n, n))
    rng = np.random.default_rng(0)
    maps = {
        "slope": np.where(east, 2.0, 12.0) + rng.uniform(0, 1, (n, n)),
        "roughness": np.where(east, 0.05, 0.6) + rng.uniform(0, 0.05, (n, n)),
        "illumination": np.where(east, 220.0, 3.0),
        "hillshade": rng.uniform(0, 255, (n, n)),
    }
    transform = Affine(2.0, 0, 10000.0, 0, -2.0, 50000.0)
    for name, values in maps.items():
        write_array(folder / f"{name}.tif", values, crs_wkt=WKT, transform=transform, provenance={},
                    units="1", description=name)


@pytest.mark.workflow
def test_dispersion_rule(tmp_path):
    site_dir = tmp_path / "results" / "terrain" / "s1"
    synthetic_terrain(site_dir)
    disp = DispersionConfig(cell_size=10.0, along_track_3sigma=180.0, cross_track_3sigma=120.0,
                            gates=[{"altitude": 1000.0, "divert_range": 100.0}]).model_dump(mode="json")
    config = {"run": {"case_study": "t", "seed": 1}, "dispersion": disp,
              "sites": {"s1": {"dtm": "results/terrain/s1/slope.tif", "landing_zone": {"center": None, "size": 400.0}}}}
    (tmp_path / "config.json").write_text(json.dumps(config))
    (tmp_path / "workflow" / "rules").mkdir(parents=True)
    (tmp_path / "scripts").mkdir()
    (tmp_path / "envs").mkdir()
    (tmp_path / "envs" / "landsafe.yaml").write_text((REPO / "envs" / "landsafe.yaml").read_text())
    (tmp_path / "scripts" / "dispersion.py").write_text((REPO / "scripts" / "dispersion.py").read_text())
    for rules in ("common.smk", "dispersion.smk"):
        (tmp_path / "workflow" / "rules" / rules).write_text((REPO / "workflow" / "rules" / rules).read_text())
    (tmp_path / "Snakefile").write_text(
        # validated once, as the project's Snakefile does (rules pass its typed sections)
        'from landsafe.config import config_dict, load_config\nconfigfile: "config.json"\n'
        "CONFIG = load_config(config, check_landers=False, check_sites=False)\n"
        "config.clear()\nconfig.update(config_dict(CONFIG))\n"
        'include: "workflow/rules/common.smk"\ninclude: "workflow/rules/dispersion.smk"\n'
        "rule all:\n    input: dispersion_targets()\n    default_target: True\n")
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "1", "--directory", str(tmp_path)],
                          cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-4000:]
    out = tmp_path / "results" / "dispersion" / "s1"
    with rasterio.open(out / "p0.tif") as src0, rasterio.open(out / "p1.tif") as src1:
        p0, p1 = src0.read(1), src1.read(1)
        assert src0.shape == (40, 40) and src0.transform.a == 10.0 and src0.crs is not None
    summary = json.loads((out / "summary.json").read_text())
    assert p0.sum() == pytest.approx(summary["mass_inside_zone"], rel=1e-12)
    assert p1.sum() == pytest.approx(p0.sum(), rel=1e-12)
    # the aim point sits on the boundary: HDA moves the mass to the flat, lit east half
    assert p0[:, :20].sum() == pytest.approx(p0[:, 20:].sum(), rel=1e-9)
    assert p1[:, 20:].sum() > 0.95 * p1.sum()
    rows = read_table(out / "encounter.csv")
    at = {(r["quantity"], float(r["threshold"])): r for r in rows}
    assert float(at[("slope", 5.0)]["p_with_hda"]) < float(at[("slope", 5.0)]["p_without_hda"])
    assert float(at[("illumination", 5.0)]["p_with_hda"]) < float(at[("illumination", 5.0)]["p_without_hda"])
