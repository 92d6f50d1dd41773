"""Result paths of every stage in one place, as PyPSA-Eur's ``resources()``: the rule files and the
``*/targets.py`` name a result only through :func:`results`.

``results("terrain/{site}/slope.tif")`` is the pattern a rule declares (Snakemake fills
``{site}``); ``results("terrain/{site}/slope.tif", site="ci-site")`` is the file a target list
asks for. A wildcard not given stays a wildcard.
"""

from __future__ import annotations

import re

__all__ = ["RESULTS", "results"]

#: The folder every result lives under, relative to the workflow directory (README, "Results").
RESULTS = "results"

_WILDCARD = re.compile(r"\{(\w+)\}")


def results(path: str, **wildcards) -> str:
    """``results/<path>`` with the ``wildcards`` given filled in, the others left as ``{name}``."""
    filled = _WILDCARD.sub(lambda m: str(wildcards[m.group(1)]) if m.group(1) in wildcards else m.group(0), path)
    unused = set(wildcards) - set(_WILDCARD.findall(path))
    if unused:
        raise ValueError(f"result path {path!r} has no wildcard(s) {sorted(unused)}")
    return f"{RESULTS}/{filled}"
