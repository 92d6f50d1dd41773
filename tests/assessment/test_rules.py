"""The assessment rules under Snakemake on a tiny synthetic site (upstream files made here).

Checks outputs (shape, CRS, value ranges), that a change of the dispersion reruns only
`safety`, and that the report renders the captions.
"""

import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
import rasterio
import yaml
from affine import Affine
from rasterio.crs import CRS

from landsafe.assessment.checks import check_assessment_outputs
from landsafe.config import config_dict, load_config
from landsafe.io import read_table
from landsafe.raster import write_array

pytestmark = pytest.mark.workflow
REPO = Path(__file__).resolve().parents[2]
MOON_SPS = CRS.from_proj4("+proj=stere +lat_0=-90 +lon_0=0 +k=1 +x_0=0 +y_0=0 +R=1737400 +units=m +no_defs").to_wkt()
PIX = Affine(2.0, 0.0, 0.0, 0.0, -2.0, 0.0)
CELL = Affine(8.0, 0.0, 0.0, 0.0, -8.0, 0.0)
GROUP_MODELS = {
    "RLL-C40-R-L": {
        "instability": {"kind": "cdf", "family": "lognormal", "params": {"mu": 3.3158, "sigma": 0.2081}},
        "primary_stroke": {"kind": "trend", "a": 5.4e-5, "b": 0.2369},
        "secondary_compression": {"kind": "trend", "a": 1.5e-3, "b": 0.1618},
        "secondary_tension": {"kind": "trend", "a": 7.4e-3, "b": -0.1414},
    },
    "RLL-soil": {"ground_contact": {"kind": "clearance_normal", "mean": 0.523, "std": 0.0134, "units": "m"}},
}
SNAKEFILE = f"""
from landsafe.config import config_dict, load_config
configfile: "config.yaml"
CONFIG = load_config(config, check_landers=False, check_sites=False)
config.clear()
config.update(config_dict(CONFIG))
include: "{REPO}/workflow/rules/common.smk"
include: "{REPO}/workflow/rules/assessment.smk"
include: "{REPO}/workflow/rules/report.smk"
rule all:
    input: assessment_targets()
"""


def snakemake(wd: Path, *args: str) -> subprocess.CompletedProcess:
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "1", *args], cwd=wd,
                          capture_output=True, text=True, env={**os.environ, "PYTHONHASHSEED": "0"}, timeout=300)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-5000:]
    return proc


def write_dispersion(wd: Path, shift: int) -> None:
    p0 = np.zeros((10, 10))
    p0[3:7, 3 + shift:7 + shift] = 1 / 16
    p1 = np.zeros((10, 10))
    p1[5, 1] = 1.0
    for name, arr in (("p0", p0), ("p1", p1)):
        write_array(wd / f"results/dispersion/demo/{name}.tif", arr, crs_wkt=MOON_SPS, transform=CELL,
                    provenance={}, units="1", description=name, dtype="float64")


@pytest.fixture(scope="module")
def wd(tmp_path_factory):
    wd = tmp_path_factory.mktemp("assessment_wf")
    cfg = config_dict(load_config({"sites": {"demo": {"dtm": "dem.tif", "landing_zone": {"size": 80.0}}},
                                   "assessment": {"failure_models": {"ground_contact": "RLL-soil"}, "plot_dpi": 50}},
                                  check_landers=False, check_sites=False))
    (wd / "config.yaml").write_text(yaml.safe_dump(cfg))
    (wd / "Snakefile").write_text(SNAKEFILE)
    n = 40
    yy, xx = np.mgrid[0:n, 0:n]
    layers = {"slope": xx * 0.8, "slope_sigma": np.full((n, n), 0.8), "roughness": np.where(yy > 30, 0.5, 0.05),
              "roughness_sigma": np.full((n, n), 0.03), "n_inliers": np.full((n, n), 9.0),
              "hillshade": (xx + yy).astype(float)}
    layers["slope"][:4, :4] = np.nan
    for name, arr in layers.items():
        write_array(wd / f"results/terrain/demo/{name}.tif", arr, crs_wkt=MOON_SPS, transform=PIX,
                    provenance={}, units="1", description=name)
    (wd / "results/failure_models").mkdir(parents=True)
    for group, modes in GROUP_MODELS.items():
        (wd / f"results/failure_models/{group}.json").write_text(
            json.dumps({"group": group, "lander": "RLL", "modes": modes}))
    write_dispersion(wd, 0)
    snakemake(wd)
    return wd


def test_outputs(wd):
    assert check_assessment_outputs(wd / "results", "demo") == []
    base = wd / "results/assessment/demo"
    for mode in ("instability", "ground_contact", "primary_stroke", "secondary_compression", "secondary_tension"):
        with rasterio.open(base / f"failure_{mode}.tif") as src:
            assert src.shape == (40, 40) and src.crs == CRS.from_wkt(MOON_SPS) and src.transform == PIX
            data = src.read(1)
        assert np.nanmin(data) >= 0 and np.nanmax(data) <= 1
    rows = {r["mode"]: r for r in read_table(base / "safety.csv")}
    assert list(rows) == ["instability", "ground_contact", "primary_stroke", "secondary_compression",
                          "secondary_tension", "any"]
    for r in rows.values():
        total = sum(float(r[f"{k}_p0"]) for k in ("p_safe", "p_fail", "p_nodata", "p_outside"))
        assert total == pytest.approx(1.0)
    assert float(rows["any"]["p_safe_p1"]) > float(rows["any"]["p_safe_p0"])
    twin = json.loads((base / "safety.json").read_text())
    assert twin["columns"]["p_safe_p0"]["unit"] == "1" and "config_hash" in twin["provenance"]
    assert "Table 8-8" in (base / "safety.md").read_text()


def test_dispersion_change_reruns_only_safety(wd):
    write_dispersion(wd, 2)
    dry = snakemake(wd, "-n", "--quiet", "rules")
    assert "safety" in dry.stdout and "failure_maps" not in dry.stdout


@pytest.mark.parametrize("edit, reruns", [
    ({"assessment": {"sites": ["demo"]}}, set()),                                   # chooses targets only
    ({"assessment": {"class_thresholds": [0.002, 0.010]}}, {"failure_maps", "safety"}),
    ({"assessment": {"plot_dpi": 60}}, {"failure_maps", "safety"}),
    ({"sites": {"demo": {"landing_zone": {"size": 60.0}}}}, {"failure_maps", "safety"}),
    ({"sites": {"demo": {"sun_azimuth": 90.0}}}, set()),                            # not read by the stage
])
def test_rerun_triggers_are_the_sections_read(wd, edit, reruns):
    """The rules take the typed sections they read (``assessment`` without ``sites``, the
    site's landing zone): editing one of them reruns the stage, editing anything else does not."""
    snakemake(wd)                   # up to date first (an earlier test may have left a job to run)
    original = (wd / "config.yaml").read_text()
    cfg = yaml.safe_load(original)
    for section, values in edit.items():
        for key, value in values.items():
            target = cfg[section][key] if section == "sites" else cfg[section]
            if section == "sites":
                target.update(value)
            else:
                target[key] = value
    try:
        (wd / "config.yaml").write_text(yaml.safe_dump(cfg))
        dry = snakemake(wd, "-n", "--quiet", "rules")
    finally:
        (wd / "config.yaml").write_text(original)
    ran = {rule for rule in ("failure_maps", "safety") if rule in dry.stdout}
    assert ran == reruns, dry.stdout


def test_report_renders(wd):
    snakemake(wd, "--report", "report.zip")
    with zipfile.ZipFile(wd / "report.zip") as z:
        html = z.read("report/report.html").decode()
        names = z.namelist()
    assert any(n.endswith("failure_maps.png") for n in names) and any(n.endswith("safety.csv") for n in names)
    assert "Zones of failure probability for site <strong>demo</strong>" in html  # caption rendered
    assert "Table 8-8" in html and "Fig. 8-9" in html


def test_slurm_profile_dry_run(wd):
    """The shipped SLURM profile parses and gives failure_maps its cluster resources."""
    dry = snakemake(wd, "-n", "--profile", str(REPO / "workflow/profiles/slurm"), "--forcerun", "failure_maps")
    text = dry.stdout + dry.stderr
    assert "rule failure_maps" in text
    assert "mem_mb=8000" in text and "runtime=30" in text


def test_checks_catch_a_broken_table(wd, tmp_path):
    import shutil

    results = tmp_path / "results"
    shutil.copytree(wd / "results", results)
    table = results / "assessment/demo/safety.json"
    doc = json.loads(table.read_text())
    doc["rows"][0]["p_fail_p0"] += 0.1
    table.write_text(json.dumps(doc))
    (results / "assessment/demo/composite.tif").unlink()
    problems = check_assessment_outputs(results, "demo")
    assert any("composite.tif: missing" in p for p in problems)
    assert any("instability p0" in p for p in problems)
