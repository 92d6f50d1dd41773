"""File lists of the campaigns stage for the Snakemake rules (``workflow/rules/campaigns.smk``)."""

from __future__ import annotations

from collections.abc import Mapping

from landsafe.campaigns.cases import config_cases, parse_case
from landsafe.campaigns.sampling import n_shards
from landsafe.paths import results

__all__ = ["campaigns_targets", "case_shard_files", "case_lander_file"]


def campaigns_targets(config: Mapping) -> list[str]:
    """``results/campaigns/{case}.nc`` of every case of the config."""
    return [results("campaigns/{case}.nc", case=case) for case in config_cases(config)]


def case_shard_files(config: Mapping, case: str) -> list[str]:
    """The shard files of a case (``shard_size`` samples each, the last one shorter)."""
    count = n_shards(config["sampling"]["n_samples"], config["sampling"]["shard_size"])
    return [results("campaigns/shards/{case}/{shard}.nc", case=case, shard=f"{s:04d}") for s in range(count)]


def case_lander_file(config: Mapping, case: str) -> str:
    """The lander specification file of a case: an input of every job that depends on the lander."""
    lander = parse_case(case).lander
    try:
        return config["landers"][lander]
    except KeyError:
        raise KeyError(f"case {case}: lander {lander!r} is not in the config's `landers`") from None
