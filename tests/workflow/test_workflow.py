"""The Snakemake backbone: dry runs of every shipped config, lint, bad config, end-to-end CI run."""

from __future__ import annotations

import json

import pytest
import yaml

from drop_test_bands import BANDS, CAUGHT, OUTCOMES, REBOUND
from workflow_helpers import REPO, run_snakemake

pytestmark = pytest.mark.workflow

SHIPPED = sorted(p.name for p in (REPO / "config").glob("*.yaml"))


@pytest.mark.parametrize("configfile", SHIPPED)
def test_dry_run_with_no_results(workflow_copy, configfile):
    proc = run_snakemake(workflow_copy, "--dry-run", "--configfile", f"config/{configfile}")
    assert "Nothing to be done" not in proc.stdout, "a dry run with no results must schedule jobs"


def test_lint_reports_nothing(workflow_copy):
    proc = run_snakemake(workflow_copy, "--lint", "--configfile", "config/ci.yaml", check=False)
    assert proc.returncode == 0, proc.stdout + proc.stderr


@pytest.mark.parametrize("edit, key", [
    ({"sampling": {"n_sampels": 3}}, "sampling.n_sampels"),
    ({"sampling": {"n_samples": -3}}, "sampling.n_samples"),
    ({"run": {"seed": "abc"}}, "run.seed"),
])
def test_invalid_config_fails_before_any_job(workflow_copy, edit, key):
    config = yaml.safe_load((workflow_copy / "config" / "ci.yaml").read_text())
    for section, values in edit.items():
        config.setdefault(section, {}).update(values)
    (workflow_copy / "config" / "bad.yaml").write_text(yaml.safe_dump(config))
    proc = run_snakemake(workflow_copy, "--cores", "1", "--configfile", "config/bad.yaml", check=False)
    assert proc.returncode != 0
    assert key in proc.stdout + proc.stderr
    assert not (workflow_copy / "results").exists() or not any((workflow_copy / "results").rglob("*.*"))


def test_end_to_end_outputs_carry_provenance(ci_run):
    import rasterio
    import xarray as xr

    results = ci_run / "results"
    files = [p for p in results.rglob("*") if p.is_file() and p.name != "README.md"]
    assert files, "the CI run produced no results"
    assert not [p for p in files if p.name.startswith(".") and ".tmp-" in p.name], "temporary files left behind"
    for path in files:
        if path.suffix == ".nc":
            with xr.open_dataset(path) as ds:
                assert "config_hash" in ds.attrs and "landsafe_version" in ds.attrs, path
        elif path.suffix == ".tif":
            with rasterio.open(path) as src:
                assert "config_hash" in src.tags() and src.crs is not None, path
        elif path.suffix == ".json":
            assert "config_hash" in json.loads(path.read_text())["provenance"], path
        elif path.suffix == ".csv":
            assert path.read_text().startswith("# "), path


def test_end_to_end_rerun_has_nothing_to_do(ci_run):
    proc = run_snakemake(ci_run, "--dry-run", "--configfile", "config/ci.yaml")
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_end_to_end_values_are_in_range(ci_run):
    """Shapes, CRS and value ranges of every stage's outputs of the CI case study."""
    import numpy as np
    import rasterio
    import xarray as xr

    from landsafe.assessment.checks import check_assessment_outputs
    from landsafe.io import read_table
    from landsafe.lander import load_lander_spec
    from landsafe.terrain.characterize import window_size

    results = ci_run / "results"
    assert check_assessment_outputs(results, "ci-site") == []

    terrain = results / "terrain" / "ci-site"
    with rasterio.open(terrain / "dem.tif") as dem:
        crs, shape = dem.crs, dem.shape
    # Physical ranges on the CI site (config/ci.yaml: 2 m/px, craters <= 150 m; the RLL footprint
    # gives the window of 7.2): a slope magnitude lies in [0, 90) deg; the roughness is the
    # deviation from the mean plane inside one footprint window, and exceeding the footprint
    # diameter would need relief steeper than 45 deg across the whole window (the site's slopes
    # stay below 50 deg; the CI run gives |R| <= 1.5 m); the plane fit uses 3..n^2 inlier nodes
    # (eq. 7.4-7.6; the CI run gives 4-9).
    config = yaml.safe_load((ci_run / "config" / "ci.yaml").read_text())
    footprint = load_lander_spec(ci_run / "config" / "landers" / "rll.yaml").footprint_diameter
    n = window_size(footprint, config["sites"]["ci-site"]["synthetic"]["pixel_size"])
    ranges = {"slope": (0, 90), "slope_sigma": (0, 90), "roughness": (-footprint, footprint),
              "roughness_sigma": (0, footprint), "n_inliers": (3, n * n)}
    for name, (lo, hi) in ranges.items():
        with rasterio.open(terrain / f"{name}.tif") as src:
            assert src.crs == crs and src.shape == shape, name
            values = src.read(1, masked=True).compressed()
            values = values[np.isfinite(values)]
            assert values.size > 0.5 * shape[0] * shape[1], f"{name}: mostly nodata"
            assert lo <= values.min() and values.max() <= hi, name
            if name == "n_inliers":
                assert np.array_equal(values, np.round(values)), "eta is a node count"

    dispersion = results / "dispersion" / "ci-site"
    masses = []
    for name in ("p0", "p1"):
        with rasterio.open(dispersion / f"{name}.tif") as src:
            assert src.crs == crs
            p = src.read(1)
            assert np.all(p >= 0) and np.isfinite(p).all()
            masses.append(p.sum())
    summary = json.loads((dispersion / "summary.json").read_text())
    assert masses[0] == pytest.approx(summary["mass_inside_zone_analytic"], abs=1e-9)
    assert masses[1] == pytest.approx(summary["mass_after_hda"], abs=1e-9) and masses[1] <= masses[0] + 1e-9

    for case in ("RLL-S20-C40-R-L", "RLL-S30-C40-R-L", "RLL-S00-F-S-L"):
        with xr.open_dataset(results / "campaigns" / f"{case}.nc") as ds:
            assert ds.sizes["sample"] == 4 and ds.attrs["case_id"] == case
            assert set(np.unique(ds["status"].values)) <= {0, 1, 2}

    rows = read_table(results / "validation" / "lem4c" / "drop_tests.csv")
    assert {row["test"] for row in rows} >= {"1", "2", "3", "4"}
    ours = {(int(row["test"]), row["quantity"]): row["ours"] for row in rows}
    for number, outcome in OUTCOMES.items():
        assert ours[(number, "outcome")] == outcome, number
    for (number, quantity), ((lo, hi), source) in BANDS.items():
        assert lo <= float(ours[(number, quantity)]) <= hi, (number, quantity, source)
    for number, rebound in REBOUND.items():
        assert float(ours[(number, "rebound")]) == rebound
    for number, limit in CAUGHT.items():
        assert 0.0 <= float(ours[(number, "face_load_delay")]) <= limit, number
