"""Target lists and input functions of ``workflow/rules/terrain.smk`` (kept here, not in the rule file).

Each takes the validated config dict first; the rule file binds it with ``functools.partial``.
"""

from __future__ import annotations

import re

__all__ = ["TERRAIN_RASTERS", "terrain_targets", "site_params", "site_constraint", "user_site_files",
           "user_illumination"]

TERRAIN_RASTERS = ("slope", "slope_sigma", "roughness", "roughness_sigma", "n_inliers")


def terrain_targets(config: dict) -> list[str]:
    """Every final output of the terrain stage for every configured site."""
    out = []
    for site in config.get("sites", {}):
        base = f"results/terrain/{site}"
        out += [f"{base}/dem.tif", f"{base}/quality.tif", f"{base}/illumination.tif", f"{base}/hillshade.tif",
                f"{base}/statistics.csv", f"{base}/plots/maps.png", f"{base}/plots/distributions.png"]
        out += [f"{base}/{name}.tif" for name in TERRAIN_RASTERS]
    return out


def site_params(config: dict, wildcards) -> dict:
    """The config section ``sites.{site}`` (a rule's params, so that editing it reruns the site)."""
    return config["sites"][wildcards.site]


def site_constraint(config: dict, kind: str) -> str:
    """Regex of the site names whose source is ``kind`` ("synthetic" or "dtm"); matches nothing if none."""
    names = [name for name, site in config.get("sites", {}).items() if site.get(kind) is not None]
    return "|".join(map(re.escape, names)) or "^$"


def user_site_files(config: dict, wildcards) -> list[str]:
    """The user DTM (and quality raster) of a ``dtm`` site: inputs of ``prepare_dtm``."""
    site = config["sites"][wildcards.site]
    return [f for f in (site.get("dtm"), site.get("quality")) if f]


def user_illumination(config: dict, wildcards) -> list[str]:
    """The user's 8-bit illumination image of a site, if any: input of ``illumination``."""
    image = config["sites"][wildcards.site].get("illumination")
    return [image] if image else []
