"""The SLURM path, proven on a real one-node cluster (workflow/profiles/slurm/local-cluster.sh).

Runs config/ci.yaml with the shipped SLURM profile and checks that every job went out through
sbatch and that every result equals in value the local ``--cores 2`` run. Skips when no cluster
answers, unless LANDSAFE_REQUIRE_CLUSTER=1 (set by .ci/run, which starts the cluster)."""

from __future__ import annotations

import os
import re
import shutil
import subprocess

import pytest

from workflow_helpers import copy_workflow, result_differences, run_snakemake

pytestmark = [pytest.mark.workflow, pytest.mark.cluster]


def _node_cpus() -> int | None:
    """CPUs of the first idle node, or None when no SLURM controller answers."""
    if shutil.which("sinfo") is None:
        return None
    proc = subprocess.run(["sinfo", "-h", "-N", "-o", "%c %T"], capture_output=True, text=True, timeout=30)
    for line in proc.stdout.splitlines():
        cpus, state = line.split()[:2]
        if state.rstrip("*") in {"idle", "mixed"}:
            return int(cpus)
    return None


@pytest.fixture(scope="module")
def slurm_run(tmp_path_factory):
    cpus = _node_cpus()
    if cpus is None:
        message = "no SLURM node answers (start one: workflow/profiles/slurm/local-cluster.sh start)"
        if os.environ.get("LANDSAFE_REQUIRE_CLUSTER") == "1":
            pytest.fail(message + "; LANDSAFE_REQUIRE_CLUSTER=1")
        pytest.skip(message)
    workdir = copy_workflow(tmp_path_factory.mktemp("slurm") / "wf")
    # --cores = the node's CPUs, so that group jobs fit the node (docs/cluster.md); a 5 s first
    # status check instead of 40 s: one-node jobs start at once
    proc = run_snakemake(workdir, "--profile", "workflow/profiles/slurm", "--cores", str(cpus),
                         "--slurm-init-seconds-before-status-checks", "5", "--configfile", "config/ci.yaml",
                         timeout=2400)
    return workdir, proc.stdout + proc.stderr


def test_every_job_went_through_sbatch(slurm_run):
    _, log = slurm_run
    stats = re.search(r"Job stats:\n(.*?)\ntotal\s+(\d+)", log, re.S)
    assert stats, "no job statistics in the log"
    rules = {ln.split()[0] for ln in stats.group(1).splitlines()[2:] if ln.strip()} - {"all"}
    submitted = re.findall(r"has been submitted with SLURM jobid (\d+) \(log: \S*/logs/slurm/(\S+?)/", log)
    assert submitted, "no job was submitted to SLURM"
    assert len({jobid for jobid, _ in submitted}) == len(submitted), "a SLURM job id was reused"
    kinds = [kind for _, kind in submitted]  # rule_<rule> or group_<group>_<rule>_<rule>...
    covered = {k[len("rule_"):] for k in kinds if k.startswith("rule_")}
    in_groups = {r for r in rules - covered if any(k.startswith("group_") and k.endswith(f"_{r}") or f"_{r}_" in k
                                                    for k in kinds)}
    assert rules == covered | in_groups, f"not submitted: {rules - covered - in_groups}"
    assert not re.search(r"^localrule (?!all:)", log, re.M), "a job ran on the submitting host"


def test_results_equal_the_local_run(slurm_run, ci_run):
    workdir, _ = slurm_run
    assert result_differences(ci_run, workdir) == []
    assert list((workdir / "results" / "campaigns").glob("*.nc")), "no campaign netCDF"
    assert (workdir / "results" / "assessment" / "ci-site" / "safety.csv").is_file()
