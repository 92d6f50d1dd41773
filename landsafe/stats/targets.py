"""File lists of the statistics stage for the Snakemake rules (``workflow/rules/statistics.smk``)."""

from __future__ import annotations

import re
from collections.abc import Mapping

from landsafe.campaigns.cases import config_cases, group_cases
from landsafe.stats.failure_models import clearance_case_of

__all__ = ["statistics_targets", "analysis_group", "group_statistics_files", "group_pattern"]


def statistics_targets(config: Mapping) -> list[str]:
    """Per-case JSON + plots and per-group failure models + plots of the config."""
    out = []
    for case in config_cases(config):
        out += [f"results/statistics/{case}.json", f"results/statistics/plots/{case}_ecdf.png",
                f"results/statistics/plots/{case}_qq.png"]
    for group in config["analysis_groups"]:
        out += [f"results/failure_models/{group['name']}.json", f"results/statistics/plots/{group['name']}_pfail.png"]
    return out


def analysis_group(config: Mapping, name: str) -> dict:
    """The analysis group called ``name``."""
    for group in config["analysis_groups"]:
        if group["name"] == name:
            return group
    raise KeyError(f"unknown analysis group {name!r}; known: {[g['name'] for g in config['analysis_groups']]}")


def group_statistics_files(config: Mapping, name: str) -> dict[str, list[str] | str]:
    """Inputs of a group's failure model: its cases' statistics and, if any, its clearance case's."""
    group = analysis_group(config, name)
    files: dict[str, list[str] | str] = {"cases": [f"results/statistics/{c}.json" for c in group_cases(group)]}
    clearance = clearance_case_of(group)
    if clearance:
        files["clearance"] = f"results/statistics/{clearance}.json"
    return files


def group_pattern(config: Mapping) -> str:
    """Wildcard constraint matching exactly the configured group names."""
    names = [re.escape(g["name"]) for g in config["analysis_groups"]]
    return "|".join(names) if names else r"(?!x)x"
