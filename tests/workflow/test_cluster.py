"""The SLURM path, proven on a real one-node cluster (workflow/profiles/slurm/local-cluster.sh).

Runs config/ci.yaml with the shipped SLURM profile, by the commands of docs/tutorials/slurm.md
(the ``slurm_tutorial`` fixture, shared with tests/docs/test_tutorials.py), and checks that
every job went out through sbatch and that every result equals in value the local
``--cores 2`` run. Skips when no cluster
answers, unless LANDSAFE_REQUIRE_CLUSTER=1 (set by .ci/run, which starts the cluster)."""

from __future__ import annotations

import re

import pytest

from workflow_helpers import result_differences

pytestmark = [pytest.mark.workflow, pytest.mark.cluster]


@pytest.fixture(scope="module")
def slurm_run(slurm_tutorial):
    """The CI case study through the SLURM profile: tutorial 4's commands as written
    (docs/tutorials/slurm.md; ``--cores`` = the node's CPUs so that group jobs fit the node, a 5 s
    first status check: one-node jobs start at once). The fixture is in tests/conftest.py."""
    return slurm_tutorial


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
