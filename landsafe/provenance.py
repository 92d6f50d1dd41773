"""Provenance attributes written into every result file.

They hold no timestamp or host name: the same config and seed must give byte-identical data
and attributes whatever machine, core count or sharding produced them.
"""

from __future__ import annotations

import hashlib
import json
import platform
from functools import cache
from importlib import metadata
from typing import Any

import landsafe


def config_hash(config: dict[str, Any]) -> str:
    """sha256 of the canonical JSON of a (validated) config dict."""
    canonical = json.dumps(config, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(canonical.encode()).hexdigest()


@cache
def package_versions() -> dict[str, str]:
    """Versions of the packages whose behaviour the numbers depend on."""
    versions = {"landsafe_version": landsafe.__version__, "python_version": platform.python_version()}
    for dist in ("drake", "numpy", "scipy", "xarray", "rasterio", "numba"):
        try:
            versions[f"{dist}_version"] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            versions[f"{dist}_version"] = "not installed"
    return versions


def provenance(config: dict[str, Any], **attrs: Any) -> dict[str, Any]:
    """Provenance of one result: config hash, case study, seed, package versions, plus ``attrs``.

    ``attrs`` carry what identifies the file (``case_id``, ``lander``, ``site`` ...); values
    that are not str/int/float are stored as JSON text so netCDF and GeoTIFF tags can hold them.
    """
    run = config.get("run", {})
    record: dict[str, Any] = {
        "config_hash": config_hash(config),
        "case_study": run.get("case_study", ""),
        "seed": run.get("seed", -1),
        **package_versions(),
    }
    for key, value in attrs.items():
        record[key] = value if isinstance(value, (str, int, float)) else json.dumps(value, sort_keys=True, default=str)
    return record
