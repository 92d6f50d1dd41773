"""Configuration of the sampling shell and of the analysis groups (thesis 6.2, 6.4, 8.2).

Units at this edge: m s-1 for velocities, deg for angles and slopes; the package converts to SI.
"""

from __future__ import annotations

import re

from pydantic import model_validator

from landsafe.schema import StrictModel, field

_FEATURE = r"^(F|B\d{2}|C\d{2})$"
_NAME = r"^[A-Za-z0-9][A-Za-z0-9._-]*$"


def _interval(default: tuple[float, float], unit: str, description: str):
    return field(default, unit=unit, description=description + " [lower, upper].")


class SamplingRanges(StrictModel):
    """Pre-processing ranges [a_lb, a_ub] of Table 6-1: every condition is drawn from U(a_lb, a_ub)."""

    v_vertical: tuple[float, float] = _interval((1.0, 3.0), "m s-1", "Vertical touchdown velocity v_v")
    v_horizontal: tuple[float, float] = _interval((0.0, 1.5), "m s-1", "Horizontal touchdown velocity v_h")
    azimuth: tuple[float, float] = _interval((-180.0, 180.0), "deg", "Ground-track azimuth chi")
    roll: tuple[float, float] = _interval((-180.0, 180.0), "deg", "Roll attitude Phi (about the vertical axis)")
    pitch: tuple[float, float] = _interval((-5.0, 5.0), "deg", "Pitch attitude Theta")
    yaw: tuple[float, float] = _interval((-5.0, 5.0), "deg", "Yaw attitude Psi")

    @model_validator(mode="after")
    def _ordered(self) -> "SamplingRanges":
        for name in type(self).model_fields:
            lo, hi = getattr(self, name)
            if not hi > lo:
                raise ValueError(f"sampling.ranges.{name}: upper ({hi}) must exceed lower ({lo})")
        if self.v_horizontal[0] < 0 or self.v_vertical[0] < 0:
            raise ValueError("sampling.ranges: velocity magnitudes cannot be negative")
        return self


class SamplingConfig(StrictModel):
    """Uniform sampling of the touchdown conditions (thesis 6.2.1, Table 6-1 pre-processing)."""

    n_samples: int = field(300, unit="1", description="Touchdown simulations per case (6.2.1: 300).", gt=0)
    shard_size: int = field(50, unit="1", description="Samples per simulate_shard job (does not change any number).",
                            gt=0)
    ranges: SamplingRanges = field(SamplingRanges, unit="1",
                                   description="Pre-processing ranges of Table 6-1 (m s-1, deg).")
    oversampling_factor: float = field(
        4.0, unit="1", gt=1,
        description="Eq. 6.11 n >> 2^k is read as n >= oversampling_factor * 2^k; fewer samples log a warning.")


class AnalysisGroup(StrictModel):
    """A lander, a feature, a soil and a gravity over a list of slopes: one case per slope (6.4, 8.2).

    Case ids are ``{lander}-S{slope:02d}-{feature}-{soil}-{gravity}`` (``landsafe.campaigns.cases``).
    """

    name: str = field(unit="1", description="Group name, e.g. RLL-C40-R-L (default: lander-feature-soil-gravity).",
                      pattern=_NAME)
    lander: str = field(unit="1", description="Lander name, a key of `landers`.", min_length=1)
    feature: str = field("F", unit="1", pattern=_FEATURE,
                         description="F flat; Bxx half-sphere boulder of height xx dm; Cxx Pike crater of diameter xx dm.")
    soil: str = field("R", unit="1", pattern=r"^[A-Z]$", description="Soil code: R rigid, S soft granular (Table 6-7).")
    gravity: str = field("L", unit="1", pattern=r"^[A-Z]$", description="Gravity code: L lunar, E Earth.")
    slopes_deg: list[int] = field(unit="deg", description="Terrain slopes, whole degrees (one case each).",
                                  min_length=1)
    clearance_case: str | None = field(
        None, unit="1",
        description="Case whose clearance distribution gives the group's ground-contact model (8.2.3: the "
                    "flat soft-soil case); default: the group's own case if it is flat, else none.")

    @model_validator(mode="before")
    @classmethod
    def _default_name(cls, data):
        if isinstance(data, dict) and data.get("name") is None and "lander" in data:
            data = {**data, "name": "-".join(str(data.get(k, d)) for k, d in
                                            (("lander", ""), ("feature", "F"), ("soil", "R"), ("gravity", "L")))}
        return data

    @model_validator(mode="after")
    def _check(self) -> "AnalysisGroup":
        if any(s < 0 or s >= 90 for s in self.slopes_deg):
            raise ValueError(f"slopes_deg must lie in [0, 90) deg, got {self.slopes_deg}")
        if len(set(self.slopes_deg)) != len(self.slopes_deg):
            raise ValueError(f"slopes_deg has duplicates: {self.slopes_deg}")
        if not re.fullmatch(_NAME[1:-1], self.lander):
            raise ValueError(f"lander name {self.lander!r} cannot be part of a case id")
        if self.clearance_case is not None:
            from landsafe.campaigns.cases import parse_case
            parse_case(self.clearance_case)
        return self
