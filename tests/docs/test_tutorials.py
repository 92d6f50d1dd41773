"""The four tutorials of docs/tutorials/ run as written, and say what they show.

Each tutorial marks the commands run here with a code block titled "... (tested)"
(tests/tutorials.py extracts and runs them, bash ``set -euo pipefail``, in page order). The
full default case study takes about 8-9 min on 2 cores, so every tutorial also gives the
rehearsal on the CI case study (``--configfile config/ci.yaml``, about 2 min) and those
rehearsal blocks are what run here; the full-study blocks, and starting / stopping the
one-node cluster (left to .ci/run), are shown on the page but not run.

Time: tutorials 1, 3 and 2 share one temporary copy of the workflow, in that order (3 and 2
each start from 1's finished run; 2 changes the dispersion settings every site shares, so it
comes last): one CI case study plus two short reruns. Tutorial 4 submits the CI case study to
the one-node SLURM in its own copy; that run is the ``slurm_tutorial`` fixture of
tests/conftest.py, which tests/workflow/test_cluster.py uses too, so the cluster runs once.
"""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import pytest

from tutorials import TESTED, code_blocks, run_tutorial, runnable_blocks
from workflow_helpers import SHARED_DATA, copy_workflow

PAGES = ("default-case-study.md", "own-dtm.md", "gnc-change.md", "slurm.md")
#: The rows of safety.md that tutorial 1 explains (lower case).
SAFETY_ROWS = ("instability", "inadvertent ground contact", "primary strut stroke limit",
               "secondary strut stroke limit (compression)", "secondary strut stroke limit (tension)", "any failure")


# --- the pages themselves (fast) ---------------------------------------------------------------

@pytest.mark.parametrize("page", PAGES)
def test_every_tutorial_has_runnable_blocks_that_bash_parses(page):
    blocks = runnable_blocks(page)
    assert blocks, f"{page}: no block titled '... {TESTED}'"
    for title, code in blocks:
        proc = subprocess.run(["bash", "-n", "-c", code], capture_output=True, text=True)
        assert proc.returncode == 0, f"{page}, '{title}': {proc.stderr}"


@pytest.mark.parametrize("page", PAGES)
def test_tested_snakemake_runs_are_rehearsals(page):
    """Every tested snakemake call is on the CI case study (never the ~7 min default one), and
    every full-study block names the default config or none."""
    for title, code in code_blocks(page):
        for call in re.findall(r"^snakemake\b.*$", code, re.M):
            rehearsal = "--configfile config/ci.yaml" in call
            if TESTED in title:
                assert rehearsal, f"{page}, '{title}': a tested run of the full study: {call}"
            else:
                assert not rehearsal, f"{page}, '{title}': a rehearsal not marked '{TESTED}': {call}"


def test_the_site_links_every_tutorial():
    nav = (Path(__file__).resolve().parents[2] / "mkdocs.yml").read_text()
    for page in PAGES:
        assert f"tutorials/{page}" in nav, f"{page} is not in mkdocs.yml's nav"


# --- the tutorials, run -------------------------------------------------------------------------

@pytest.fixture(scope="module")
def tutorial_dir(tmp_path_factory) -> Path:
    """A copy of the workflow with ``../shared/data`` beside it (a link to the real folder when it
    exists), as in the repository."""
    root = tmp_path_factory.mktemp("tutorials")
    if SHARED_DATA.is_dir():
        (root / "shared").mkdir()
        (root / "shared" / "data").symlink_to(SHARED_DATA)
    return copy_workflow(root / "wf")


@pytest.fixture(scope="module")
def tutorial_1(tutorial_dir):
    return run_tutorial("default-case-study.md", tutorial_dir)


@pytest.mark.workflow
def test_tutorial_1_default_case_study(tutorial_1, tutorial_dir):
    """The rehearsal writes the safety table the page explains: every Table 8-8 row it names,
    both columns (without / with HDA) as probabilities, and the report."""
    safety_md = (tutorial_dir / "results" / "assessment" / "ci-site" / "safety.md").read_text()
    assert safety_md in tutorial_1, "the page's `cat safety.md` did not print the table"
    for row in SAFETY_ROWS:
        assert row in safety_md.lower(), f"safety.md has no row '{row}' (the page explains it)"
    doc = json.loads((tutorial_dir / "results" / "assessment" / "ci-site" / "safety.json").read_text())
    text = json.dumps(doc)
    for column in ("p_safe_p0", "p_safe_p1", "p_nodata_p0", "p_outside_p0", "p_safe_if_unassessed_safe_p0"):
        assert column in text, f"safety.json lacks the column {column} the page names"
    assert "config_hash" in tutorial_1, "the provenance block printed no config hash"
    assert (tutorial_dir / "results" / "report.html").stat().st_size > 100_000
    assert list((tutorial_dir / "results" / "statistics" / "plots").glob("*_pfail.png"))


@pytest.fixture(scope="module")
def tutorial_3(tutorial_1, tutorial_dir):
    campaigns = sorted((tutorial_dir / "results" / "campaigns").rglob("*.nc"))
    before = {p: p.stat().st_mtime_ns for p in campaigns}
    statistics = {p: p.read_text() for p in (tutorial_dir / "results" / "statistics").glob("*.json")}
    return run_tutorial("gnc-change.md", tutorial_dir), before, statistics


@pytest.mark.workflow
def test_tutorial_3_gnc_change_reruns_no_simulation(tutorial_3, tutorial_dir):
    """The dry run lists the statistics and assessment rules and no simulation; the rerun leaves
    every campaign file untouched and re-weights the statistics."""
    log, campaigns_before, statistics_before = tutorial_3
    dry = log.split("### gnc-change.md: Rerun")[0].split("### gnc-change.md: Dry run")[1]
    for rule in ("case_statistics", "failure_models", "failure_maps", "safety"):
        assert re.search(rf"^{rule}\b", dry, re.M), f"the dry run does not list {rule}:\n{dry[-2000:]}"
    for rule in ("simulate_shard", "aggregate_case"):
        assert not re.search(rf"^{rule}\b", dry, re.M), f"the dry run lists {rule}: a simulation"
    assert campaigns_before, "no campaign file after tutorial 1"
    assert {p: p.stat().st_mtime_ns for p in campaigns_before} == campaigns_before, "a campaign file was rewritten"
    changed = [p for p, text in statistics_before.items() if p.read_text() != text]
    assert changed, "no statistics file changed: the GNC change was not applied"


@pytest.mark.workflow
@pytest.mark.realdata
def test_tutorial_2_own_dtm(shared_data, tutorial_3, tutorial_dir):
    """The NAC DTM becomes a site: its terrain rasters keep the DTM's CRS and pixel size, and it
    gets its safety table (after tutorial 3, see the module docstring). Skips without
    ../shared/data (the ``shared_data`` fixture)."""
    import rasterio

    log = run_tutorial("own-dtm.md", tutorial_dir)
    dry = log.split("### own-dtm.md: Dry run")[1]
    assert not re.search(r"^simulate_shard\b", dry, re.M), "a new site simulated touchdowns"
    site = tutorial_dir / "results" / "assessment" / "nac-s85"
    safety_md = (site / "safety.md").read_text()
    assert safety_md in log
    for row in SAFETY_ROWS:
        assert row in safety_md.lower()
    with rasterio.open(shared_data / "moon_s85_nac_stereo_1p08m.tif") as src, \
            rasterio.open(tutorial_dir / "results" / "terrain" / "nac-s85" / "slope.tif") as slope:
        assert slope.crs.to_wkt() == src.crs.to_wkt()
        assert slope.res == pytest.approx(src.res)
        assert slope.shape == (src.height, src.width)


@pytest.mark.workflow
@pytest.mark.cluster
def test_tutorial_4_slurm(slurm_tutorial):
    """Tutorial 4 as written: every job of the CI case study went out through sbatch and the
    safety table came back (tests/workflow/test_cluster.py compares every value with a local run)."""
    workdir, log = slurm_tutorial
    assert re.search(r"has been submitted with SLURM jobid \d+", log), "no job was submitted to SLURM"
    assert not re.search(r"^localrule (?!all:)", log, re.M), "a job ran on the submitting host"
    safety_md = (workdir / "results" / "assessment" / "ci-site" / "safety.md").read_text()
    assert safety_md in log
