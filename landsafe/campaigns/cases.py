"""Case identifiers of the thesis: ``{lander}-S{slope:02d}-{feature}-{soil}-{gravity}`` (6.2.1, 6.4, 8.2).

Examples: ``LEM-4C-S05-F-R-L`` (LEM-4C, 5 deg slope, flat, rigid, lunar), ``RLL-S25-C40-R-L``.
Feature codes (readings of Table 6-7, 7.3 and 8.2.1; the number is a length in dm):

* ``F``   flat plane;
* ``Bxx`` half-sphere boulder of *height* xx dm (Table 6-7: B05 = "0.5 m height"); h/d = 0.5
  (7.3), so its diameter is 2 * xx dm;
* ``Cxx`` Pike crater of *diameter* xx dm (6.4: C25 = "d = 2.5 m"; 8.2: C40 = the 4 m crater).

The lander name may itself contain hyphens (LEM-4C), so ids are parsed from the right.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

__all__ = ["Feature", "Case", "CaseIdError", "parse_feature", "parse_case", "format_case", "group_cases",
           "config_cases", "case_groups"]

CASE_PATTERN = r"[A-Za-z0-9][A-Za-z0-9._]*(?:-[A-Za-z0-9._]+)*-S\d\d+-(?:F|B\d\d|C\d\d)-[A-Z]-[A-Z]"
_CASE_RE = re.compile(r"^(?P<lander>.+)-S(?P<slope>\d{2,})-(?P<feature>F|B\d{2}|C\d{2})-(?P<soil>[A-Z])-(?P<gravity>[A-Z])$")


class CaseIdError(ValueError):
    """A malformed case id or feature code."""


@dataclass(frozen=True)
class Feature:
    """A terrain feature of a case: ``kind`` "flat", "boulder" or "crater", ``size_dm`` its code number."""

    code: str
    kind: str
    size_dm: int = 0

    @property
    def diameter(self) -> float:
        """Feature diameter in m (0 for flat): boulder 2 h (h/d = 0.5, 7.3), crater d."""
        if self.kind == "boulder":
            return 2.0 * self.size_dm / 10.0
        return self.size_dm / 10.0

    @property
    def height(self) -> float:
        """Boulder height in m (the B number); 0 otherwise."""
        return self.size_dm / 10.0 if self.kind == "boulder" else 0.0

    def build(self, center=(0.0, 0.0)):
        """The ``landsafe.terrain.features`` object (None for a flat plane)."""
        from landsafe.terrain.features import HalfSphereBoulder, PikeCrater

        if self.kind == "boulder":
            return HalfSphereBoulder(diameter=self.diameter, center=center)
        if self.kind == "crater":
            return PikeCrater(diameter=self.diameter, center=center)
        return None

    def describe(self) -> str:
        if self.kind == "boulder":
            return f"half-sphere boulder, height {self.height:g} m, diameter {self.diameter:g} m"
        if self.kind == "crater":
            return f"Pike crater, diameter {self.diameter:g} m"
        return "flat plane"


def parse_feature(code: str) -> Feature:
    """``F``, ``Bxx`` or ``Cxx`` -> :class:`Feature`."""
    m = re.fullmatch(r"(F)|([BC])(\d{2})", str(code))
    if not m:
        raise CaseIdError(f"feature code {code!r}: expected F, Bxx (boulder height, dm) or Cxx (crater diameter, dm)")
    if m.group(1):
        return Feature("F", "flat", 0)
    size = int(m.group(3))
    if size == 0:
        raise CaseIdError(f"feature code {code!r}: size 00 is not a feature (use F)")
    return Feature(code, "boulder" if m.group(2) == "B" else "crater", size)


@dataclass(frozen=True)
class Case:
    """One sampling series: fixed lander, slope, feature, soil and gravity (6.2.1)."""

    lander: str
    slope_deg: int
    feature: Feature
    soil: str
    gravity: str

    @property
    def id(self) -> str:
        return format_case(self.lander, self.slope_deg, self.feature.code, self.soil, self.gravity)

    def __str__(self) -> str:
        return self.id


def format_case(lander: str, slope_deg: int, feature: str, soil: str, gravity: str) -> str:
    """The case id, e.g. ``format_case("LEM-4C", 15, "F", "R", "L") == "LEM-4C-S15-F-R-L"``."""
    if int(slope_deg) != slope_deg or slope_deg < 0:
        raise CaseIdError(f"slope {slope_deg!r}: case ids hold whole, non-negative degrees")
    case_id = f"{lander}-S{int(slope_deg):02d}-{parse_feature(feature).code}-{soil}-{gravity}"
    parse_case(case_id)
    return case_id


def parse_case(case_id: str) -> Case:
    """Parse ``{lander}-S{slope}-{feature}-{soil}-{gravity}``; :class:`CaseIdError` names what is wrong."""
    m = _CASE_RE.fullmatch(str(case_id))
    if not m or not re.fullmatch(CASE_PATTERN, str(case_id)):
        raise CaseIdError(f"case id {case_id!r}: expected {{lander}}-S{{slope:02d}}-{{F|Bxx|Cxx}}-{{soil}}-{{gravity}}, "
                          "e.g. LEM-4C-S15-F-R-L or RLL-S25-C40-R-L")
    return Case(m["lander"], int(m["slope"]), parse_feature(m["feature"]), m["soil"], m["gravity"])


def _get(group: Any, key: str):
    return group[key] if isinstance(group, Mapping) else getattr(group, key)


def group_cases(group: Any) -> list[str]:
    """Case ids of an analysis group (a mapping or an ``AnalysisGroup``), in slope order."""
    return [format_case(_get(group, "lander"), s, _get(group, "feature"), _get(group, "soil"), _get(group, "gravity"))
            for s in sorted(_get(group, "slopes_deg"))]


def case_groups(groups: Iterable[Any]) -> dict[str, list[str]]:
    """Group name -> its case ids."""
    return {_get(g, "name"): group_cases(g) for g in groups}


def config_cases(config: Any) -> list[str]:
    """All case ids of a config (dict or ``Config``): every group's cases plus clearance cases, no repeats."""
    groups = config["analysis_groups"] if isinstance(config, Mapping) else config.analysis_groups
    ids: list[str] = []
    for g in groups:
        ids.extend(group_cases(g))
        extra = _get(g, "clearance_case")
        if extra:
            ids.append(extra)
    return list(dict.fromkeys(ids))
