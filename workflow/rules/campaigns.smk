# Rules of the campaigns stage: the sampling shell of thesis 6.2, sharded (docs/campaigns.md).
#
# Caching (thesis 6.3.1): these rules read only `run.seed`, `sampling` and `touchdown` (params)
# and the lander spec (input). The GNC dispersion (`gnc`) is read by post-processing only, so
# changing it schedules no simulation; changing the seed, the sampling or the lander re-runs
# exactly the cases that depend on it.

from functools import partial

from landsafe.campaigns import targets as campaigns_files
from landsafe.campaigns.cases import CASE_PATTERN


wildcard_constraints:
    case=CASE_PATTERN,
    shard=r"\d\d\d\d",


campaigns_targets = partial(campaigns_files.campaigns_targets, config)


rule simulate_shard:
    input:
        lander=lambda wildcards: campaigns_files.case_lander_file(config, wildcards.case),
    output:
        results("campaigns/shards/{case}/{shard}.nc"),
    params:
        seed=config["run"]["seed"],
        sampling=Section(CONFIG.sampling),
        touchdown=Section(CONFIG.touchdown),
    log:
        "logs/simulate_shard/{case}/{shard}.log",
    benchmark:
        "benchmarks/simulate_shard/{case}/{shard}.tsv"
    resources:
        mem_mb=1500,
        runtime=lambda wildcards: max(10, config["sampling"]["shard_size"]),
    threads: 1
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/simulate_shard.py"


rule aggregate_case:
    input:
        shards=lambda wildcards: campaigns_files.case_shard_files(config, wildcards.case),
        lander=lambda wildcards: campaigns_files.case_lander_file(config, wildcards.case),
    output:
        results("campaigns/{case}.nc"),
    params:
        seed=config["run"]["seed"],
        sampling=Section(CONFIG.sampling),
        touchdown=Section(CONFIG.touchdown),
    log:
        "logs/aggregate_case/{case}.log",
    benchmark:
        "benchmarks/aggregate_case/{case}.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/aggregate_case.py"
