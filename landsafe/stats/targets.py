"""File lists of the statistics stage for the Snakemake rules (``workflow/rules/statistics.smk``)."""

from __future__ import annotations

import re
from collections.abc import Mapping

from landsafe.campaigns.cases import config_cases, group_cases
from landsafe.paths import results
from landsafe.stats.failure_models import clearance_case_of

__all__ = ["statistics_targets", "analysis_group", "group_section", "group_statistics_files", "group_pattern",
           "CASE_STATISTICS", "CASE_ECDF", "CASE_QQ", "FAILURE_MODEL", "GROUP_PFAIL"]

#: Result paths of the stage (``landsafe.paths.results`` patterns; the rules declare the same).
CASE_STATISTICS = "statistics/{case}.json"
CASE_ECDF = "statistics/plots/{case}_ecdf.png"
CASE_QQ = "statistics/plots/{case}_qq.png"
FAILURE_MODEL = "failure_models/{group}.json"
GROUP_PFAIL = "statistics/plots/{group}_pfail.png"
#: A case's campaign (``workflow/rules/campaigns.smk``'s ``aggregate_case`` output).
CAMPAIGN = "campaigns/{case}.nc"


def statistics_targets(config: Mapping) -> list[str]:
    """Per-case JSON + plots and per-group failure models + plots of the config."""
    out = []
    for case in config_cases(config):
        out += [results(p, case=case) for p in (CASE_STATISTICS, CASE_ECDF, CASE_QQ)]
    for group in config["analysis_groups"]:
        out += [results(p, group=group["name"]) for p in (FAILURE_MODEL, GROUP_PFAIL)]
    return out


def analysis_group(config: Mapping, name: str) -> dict:
    """The analysis group called ``name``."""
    for group in config["analysis_groups"]:
        if group["name"] == name:
            return group
    raise KeyError(f"unknown analysis group {name!r}; known: {[g['name'] for g in config['analysis_groups']]}")


def group_section(config, name: str):
    """Rule param: the typed analysis group ``name`` of the validated ``Config`` (``landsafe.schema.Section``)."""
    from landsafe.schema import Section

    by_name = {group.name: group for group in config.analysis_groups}
    if name not in by_name:
        raise KeyError(f"unknown analysis group {name!r}; known: {sorted(by_name)}")
    return Section(by_name[name])


def group_statistics_files(config: Mapping, name: str) -> dict[str, list[str] | str]:
    """Inputs of a group's failure model: its cases' statistics and campaigns (the MLE curves fit the
    touchdowns) and, if any, its clearance case's."""
    group = analysis_group(config, name)
    cases = group_cases(group)
    files: dict[str, list[str] | str] = {"cases": [results(CASE_STATISTICS, case=c) for c in cases],
                                         "campaigns": [results(CAMPAIGN, case=c) for c in cases]}
    clearance = clearance_case_of(group)
    if clearance:
        files["clearance"] = results(CASE_STATISTICS, case=clearance)
        files["clearance_campaign"] = results(CAMPAIGN, case=clearance)
    return files


def group_pattern(config: Mapping) -> str:
    """Wildcard constraint matching exactly the configured group names."""
    names = [re.escape(g["name"]) for g in config["analysis_groups"]]
    return "|".join(names) if names else r"(?!x)x"
