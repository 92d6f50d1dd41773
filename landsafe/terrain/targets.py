"""Target lists and input functions of ``workflow/rules/terrain.smk`` (kept here, not in the rule file).

Each takes the validated config first (the dict; ``site_params`` the typed ``Config``); the rule file binds it
with ``functools.partial``.
"""

from __future__ import annotations

import re

from landsafe.paths import results

__all__ = ["TERRAIN_RASTERS", "SITE_PATTERN", "SITE_FILES", "terrain_targets", "site_params", "site_constraint",
           "user_site_files",
           "user_illumination"]

TERRAIN_RASTERS = ("slope", "slope_sigma", "roughness", "roughness_sigma", "n_inliers")
#: Site names (the ``{site}`` wildcard of every rule; ``workflow/rules/common.smk``).
SITE_PATTERN = r"[A-Za-z0-9][A-Za-z0-9_.-]*"
#: The site's other final files under ``results/terrain/{site}/``.
SITE_FILES = ("dem.tif", "quality.tif", "illumination.tif", "hillshade.tif", "statistics.csv", "plots/maps.png",
              "plots/distributions.png")


def terrain_targets(config: dict) -> list[str]:
    """Every final output of the terrain stage for every configured site."""
    out = []
    for site in config.get("sites", {}):
        names = (*SITE_FILES, *(f"{name}.tif" for name in TERRAIN_RASTERS))
        out += [results("terrain/{site}/{name}", site=site, name=name) for name in names]
    return out


def site_params(config, wildcards):
    """The typed section ``sites.{site}`` of the validated ``Config`` (a rule's params, so that
    editing it reruns the site; ``landsafe.schema.Section``)."""
    from landsafe.schema import Section

    return Section(config.sites[wildcards.site])


def landing_zone_params(config, wildcards):
    """The typed section ``sites.{site}.landing_zone`` (a rule's params: editing the zone reruns
    the jobs that read it, and only the zone, not the rest of the site)."""
    from landsafe.schema import Section

    return Section(config.sites[wildcards.site].landing_zone)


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
