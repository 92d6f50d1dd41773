"""Caching by rule inputs (thesis 6.3.1): GNC changes schedule no simulation; seed, sampling,
lander and terrain changes re-run exactly the affected cases. Proven with snakemake dry runs on a
workflow copy whose outputs are registered with ``--touch`` (no simulation is run)."""

from __future__ import annotations

import os
import re
from collections import defaultdict
from pathlib import Path

import pytest
import yaml

from workflow_helpers import copy_workflow, run_snakemake

from landsafe.campaigns.cases import config_cases
from landsafe.campaigns.sampling import n_shards
from landsafe.config import config_dict, load_config

pytestmark = pytest.mark.workflow

BASE = {
    "run": {"case_study": "rerun-test", "seed": 11},
    "landers": {"LEM-4C": "config/landers/lem4c.yaml", "RLL": "config/landers/rll.yaml"},
    "validation": {"enabled": False},
    "sampling": {"n_samples": 4, "shard_size": 2},
    "analysis_groups": [
        {"name": "RLL-C40-R-L", "lander": "RLL", "feature": "C40", "slopes_deg": [20, 30],
         "clearance_case": "RLL-S00-F-S-L"},
        {"name": "LEM-4C-F-R-L", "lander": "LEM-4C", "feature": "F", "slopes_deg": [5]},
    ],
}


def outputs(cfg: dict) -> list[list[str]]:
    """The files of the campaigns and statistics stages, in dependency order (one list per level)."""
    c = config_dict(load_config(cfg, check_landers=False))
    cases = config_cases(c)
    count = n_shards(c["sampling"]["n_samples"], c["sampling"]["shard_size"])
    return [
        [f"results/campaigns/shards/{k}/{s:04d}.nc" for k in cases for s in range(count)],
        [f"results/campaigns/{k}.nc" for k in cases],
        [f for k in cases for f in (f"results/statistics/{k}.json", f"results/statistics/plots/{k}_ecdf.png",
                                    f"results/statistics/plots/{k}_qq.png")],
        [f"results/failure_models/{g['name']}.json" for g in c["analysis_groups"]]
        + [f"results/statistics/plots/{g['name']}_pfail.png" for g in c["analysis_groups"]],
    ]


def targets(cfg: dict) -> list[str]:
    return outputs(cfg)[-1]


def write_config(wf: Path, cfg: dict) -> Path:
    path = wf / "config" / "rerun-test.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def scheduled(wf: Path, cfg: dict) -> dict[str, set[str]]:
    """rule -> set of wildcard strings of the jobs a dry run schedules."""
    path = write_config(wf, cfg)
    proc = run_snakemake(wf, "--dry-run", *targets(cfg), "--configfile", str(path))
    jobs: dict[str, set[str]] = defaultdict(set)
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", proc.stdout):
        m = re.match(r"(?:local)?rule (\w+):", block.strip())
        if m:
            w = re.search(r"wildcards: (.*)", block)
            jobs[m.group(1)].add(w.group(1).strip() if w else "")
    return jobs


def register(wf: Path) -> Path:
    """Make ``wf``'s outputs exist with their metadata (params, inputs) recorded, as after a real run."""
    path = write_config(wf, BASE)
    run_snakemake(wf, "--touch", "--cores", "1", *targets(BASE), "--configfile", str(path))
    # outputs newer than every input and script (Snakemake compares script mtimes for its code trigger)
    t = max(p.stat().st_mtime for p in wf.rglob("*") if p.is_file()) + 10
    for level, files in enumerate(outputs(BASE)):
        for f in files:
            p = (wf / f).resolve()
            p.parent.mkdir(parents=True, exist_ok=True)
            p.touch()
            os.utime(p, (t + level, t + level))
    assert not scheduled(wf, BASE), "the registered workflow should be up to date"
    return wf


@pytest.fixture(scope="module")
def registered(tmp_path_factory):
    """A registered workflow copy shared by the tests that only dry-run (they never change inputs)."""
    return register(copy_workflow(tmp_path_factory.mktemp("rerun") / "wf"))


def _cases(jobs, rule="simulate_shard"):
    return {re.search(r"case=([^,]+)", w).group(1) for w in jobs.get(rule, set())}


def test_gnc_change_schedules_no_simulation(registered):
    cfg = {**BASE, "gnc": {"pitch": {"distribution": "normal", "mean": 0.0, "three_sigma": 2.0},
                           "yaw": {"distribution": "normal", "mean": 0.0, "three_sigma": 2.0}}}
    jobs = scheduled(registered, cfg)
    assert "simulate_shard" not in jobs and "aggregate_case" not in jobs
    assert _cases(jobs, "case_statistics") == set(config_cases(config_dict(load_config(BASE, check_landers=False))))
    assert len(jobs["failure_models"]) == 2


def test_seed_sampling_and_touchdown_changes_rerun_every_case(registered):
    all_cases = set(config_cases(config_dict(load_config(BASE, check_landers=False))))
    for change in ({"run": {**BASE["run"], "seed": 12}},
                   {"sampling": {**BASE["sampling"], "ranges": {"v_vertical": [1.0, 3.5]}}},
                   {"touchdown": {"t_max": 4.0}}):
        jobs = scheduled(registered, {**BASE, **change})
        assert _cases(jobs) == all_cases, change
        assert len(jobs["simulate_shard"]) == 2 * len(all_cases)


def test_lander_change_reruns_only_its_cases(workflow_copy):
    wf = register(workflow_copy)
    spec = wf / "config" / "landers" / "lem4c.yaml"
    spec.write_text(spec.read_text() + "\n# edited\n")
    newest = max(p.stat().st_mtime for p in (wf / "results").rglob("*") if p.is_file())
    os.utime(spec, (newest + 5, newest + 5))  # edited after the (registered) run
    jobs = scheduled(wf, BASE)
    assert _cases(jobs) == {"LEM-4C-S05-F-R-L"}
    assert "RLL-S20-C40-R-L" not in _cases(jobs, "case_statistics")


def test_terrain_change_runs_only_the_new_cases(registered):
    groups = [dict(BASE["analysis_groups"][0], feature="C25", name="RLL-C25-R-L"), BASE["analysis_groups"][1]]
    jobs = scheduled(registered, {**BASE, "analysis_groups": groups})
    assert _cases(jobs) == {"RLL-S20-C25-R-L", "RLL-S30-C25-R-L"}
