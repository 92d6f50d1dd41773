"""File names of the assessment stage for a (validated, dict) config: what the rules ask for.

Used by ``workflow/rules/assessment.smk`` (kept free of Python functions, `snakemake --lint`);
errors name the config key and fail before any job is scheduled.
"""

from __future__ import annotations

import os
from typing import Any, Mapping

from landsafe.assessment.failure_maps import MODES
from landsafe.paths import results
from landsafe.stats.targets import FAILURE_MODEL

__all__ = ["assessment_sites", "failure_model_file", "assessment_targets", "SITE_OUTPUTS"]

#: Per-site outputs besides failure_{mode}.tif and failure_{mode}_upper.tif (the 95 % bound maps).
SITE_OUTPUTS = ("composite.tif", "composite_upper.tif", "composite_classes.tif", "failure_maps.json", "failure_maps.png",
                "safety.csv", "safety.json", "safety.md", "contributions.png")


def assessment_sites(config: Mapping[str, Any]) -> list[str]:
    """Sites to assess: ``assessment.sites``, or every configured site."""
    chosen = config["assessment"]["sites"]
    if chosen is None:
        return list(config["sites"])
    unknown = [s for s in chosen if s not in config["sites"]]
    if unknown:
        raise ValueError(f"config key 'assessment.sites': unknown site(s) {unknown}; known: {sorted(config['sites'])}")
    return list(chosen)


def failure_model_file(config: Mapping[str, Any], mode: str) -> str:
    """The failure-model JSON (statistics stage) feeding ``mode`` (``assessment.failure_models``).

    A group that is not an analysis group must already exist as a file (failure models brought
    along); otherwise the error names the key.
    """
    group = config["assessment"]["failure_models"][mode]
    path = results(FAILURE_MODEL, group=group)
    names = sorted(g["name"] for g in config.get("analysis_groups", []))
    if group not in names and not os.path.exists(path):
        raise ValueError(f"config key 'assessment.failure_models.{mode}': {group!r} is no analysis group "
                         f"(known: {names}) and {path} does not exist")
    return path


def assessment_targets(config: Mapping[str, Any]) -> list[str]:
    """Every final output of the stage for the current config."""
    targets = []
    for site in assessment_sites(config):
        targets += [results("assessment/{site}/failure_{mode}{upper}.tif", site=site, mode=mode, upper=upper)
                    for mode in MODES for upper in ("", "_upper")]
        targets += [results("assessment/{site}/{name}", site=site, name=name) for name in SITE_OUTPUTS]
    return targets
