"""Output paths of the dispersion stage (workflow/rules/dispersion.smk)."""

from __future__ import annotations

from landsafe.paths import results

OUTPUTS = ("p0.tif", "p1.tif", "encounter.csv", "encounter.json", "summary.json",
           "cells.png", "contours.png", "encounter.png")


def dispersion_targets(config: dict) -> list[str]:
    """Every final file of the stage: the outputs of rule ``dispersion`` for every site."""
    return [results("dispersion/{site}/{name}", site=site, name=name) for site in config.get("sites", {})
            for name in OUTPUTS]
