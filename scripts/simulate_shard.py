"""Snakemake shim of rule simulate_shard:
one shard of a case's sampling series -> results/campaigns/shards/{case}/{shard}.nc."""

from landsafe.campaigns.stage import run_simulate_shard

run_simulate_shard(snakemake)  # noqa: F821 (injected by Snakemake)
