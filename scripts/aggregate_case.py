"""Snakemake shim of rule aggregate_case: the shards of a case -> results/campaigns/{case}.nc."""

from landsafe.campaigns.stage import run_aggregate_case

run_aggregate_case(snakemake)  # noqa: F821 (injected by Snakemake)
