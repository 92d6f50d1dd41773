"""Output paths of the validation stage for a config (used by workflow/rules/touchdown.smk)."""

from __future__ import annotations

from landsafe.paths import results

OUTDIR = results("validation/lem4c")


def validation_files(config: dict) -> dict:
    """Named outputs of rule ``validate_lem4c`` for the configured drop tests."""
    tests = config["validation"]["tests"]
    return {"drop_tests": f"{OUTDIR}/drop_tests.csv", "consistency": f"{OUTDIR}/consistency.csv",
            "series": [f"{OUTDIR}/test{n}.nc" for n in tests], "plots": [f"{OUTDIR}/test{n}.png" for n in tests],
            "animations": [f"{OUTDIR}/test{n}.html" for n in tests]}  # rule animate_drop_tests


def touchdown_targets(config: dict) -> list[str]:
    """Final outputs of the touchdown stage (``rule all``); none if validation is off."""
    if not config["validation"]["enabled"]:
        return []
    files = validation_files(config)
    return [files["drop_tests"], files["consistency"], *files["series"], *files["plots"], *files["animations"]]


def validation_lander(config: dict, wildcards=None) -> str:
    """The spec file of the lander being validated (an input of the rule)."""
    return config["landers"][config["validation"]["lander"]]
