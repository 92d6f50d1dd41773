"""Configuration of the sampling proposal and of the analysis groups (thesis 6.2, 6.4, 8.2).

Units at this edge: m s-1 for velocities, deg for angles and slopes; the package converts to SI.

Proposal (SPEC-INDEX "6.2 sampling and 6.10 bounds"): the default draws each touchdown from the
defensive mixture q = alpha * (design GNC law cut to the box) + (1 - alpha) * U(box); ``shell``
is the thesis's uniform box of Table 6-1 (6.2.1), ``gnc`` the design law cut to the box alone.
The design law is part of the sampling (it decides where the touchdowns are), so it lives here,
not in the post-processing ``gnc:`` section: changing ``gnc:`` re-weights (p / q), changing
``sampling.design_gnc`` re-simulates.
"""

from __future__ import annotations

import re
from typing import Literal

from pydantic import model_validator

from landsafe.schema import StrictModel, field
from landsafe.stats.config import GncConfig

_FEATURE = r"^(F|B\d{2}|C\d{2})$"
_NAME = r"^[A-Za-z0-9][A-Za-z0-9._-]*$"


def _interval(default: tuple[float, float], unit: str, description: str):
    return field(default, unit=unit, description=description + " [lower, upper].")


#: Pre-processing ranges of Table 6-1 (m s-1, deg): the ``shell`` proposal's default box.
TABLE_6_1_RANGES = {"v_vertical": (1.0, 3.0), "v_horizontal": (0.0, 1.5), "azimuth": (-180.0, 180.0),
                    "roll": (-180.0, 180.0), "pitch": (-5.0, 5.0), "yaw": (-5.0, 5.0)}
#: Default box of the ``mixture`` / ``gnc`` proposals (m s-1, deg): about +-4.5 sigma of each
#: Gaussian law of Table 6-1 (v_v 2.0 +- 1.5, pitch/yaw +- 7.5) and the Rayleigh v_h to 4.5 sigma
#: (1.5 m s-1, tail exp(-4.5^2 / 2) = 4.0e-5), so the GNC mass outside the box is 6.0e-5 instead of
#: Table 6-1's 0.81 % (which is the order of the 0.5 % / 1 % class thresholds of Fig. 8-9).
MIXTURE_RANGES = {"v_vertical": (0.5, 3.5), "v_horizontal": (0.0, 1.5), "azimuth": (-180.0, 180.0),
                  "roll": (-180.0, 180.0), "pitch": (-7.5, 7.5), "yaw": (-7.5, 7.5)}


class SamplingRanges(StrictModel):
    """The sampling box [a_lb, a_ub] per condition (Table 6-1 pre-processing for the shell).

    Keys not given take the default box of the proposal: Table 6-1's for ``shell``, the widened
    +-4.5 sigma box for ``mixture`` and ``gnc`` (shown here).
    """

    v_vertical: tuple[float, float] = _interval(MIXTURE_RANGES["v_vertical"], "m s-1",
                                                "Vertical touchdown velocity v_v")
    v_horizontal: tuple[float, float] = _interval(MIXTURE_RANGES["v_horizontal"], "m s-1",
                                                  "Horizontal touchdown velocity v_h")
    azimuth: tuple[float, float] = _interval(MIXTURE_RANGES["azimuth"], "deg", "Ground-track azimuth chi")
    roll: tuple[float, float] = _interval(MIXTURE_RANGES["roll"], "deg", "Roll attitude Phi (about the vertical axis)")
    pitch: tuple[float, float] = _interval(MIXTURE_RANGES["pitch"], "deg", "Pitch attitude Theta")
    yaw: tuple[float, float] = _interval(MIXTURE_RANGES["yaw"], "deg", "Yaw attitude Psi")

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
    """Sampling of the touchdown conditions: the proposal q and its box (6.2.1; SPEC-INDEX 6.2)."""

    n_samples: int = field(
        450, unit="1", gt=0,
        description="Touchdown simulations per case (thesis 6.2.1: 300). 450 with the mixture at alpha 0.7 "
                    "(w_max 1.42) puts a zero-failure 95 % bound at 1.42 (1 - 0.05^(1/450)) + 6e-5 = 0.95 % <= 1 %.")
    shard_size: int = field(50, unit="1", description="Samples per simulate_shard job (does not change any number).",
                            gt=0)
    proposal: Literal["mixture", "gnc", "shell"] = field(
        "mixture", unit="1",
        description="Sampling law q: defensive mixture alpha * (design GNC law cut to the box) + (1 - alpha) * "
                    "uniform box (default); gnc = the design law cut to the box; shell = the thesis's uniform "
                    "box of Table 6-1 (kept for Table 6-3 comparisons).")
    alpha: float = field(
        0.7, unit="1", gt=0, lt=1,
        description="Mixture weight of the design GNC law (mixture only). Larger alpha: smaller largest weight "
                    "w_max < 1/alpha and larger ESS, but a weaker defence when gnc: is changed "
                    "(w' <= p' / ((1 - alpha) u)). 0.7 on the default box with Table 6-1's law: ESS/N 0.74, "
                    "w_max 1.42, and a changed law's weights stay below 3.3 p'/u.")
    design_gnc: GncConfig = field(
        GncConfig, unit="1",
        description="GNC law the mixture / gnc proposals draw from (default Table 6-1). Stored with the "
                    "campaign; the post-processing gnc: section re-weights to any other law without simulation.")
    ranges: SamplingRanges = field(SamplingRanges, unit="1",
                                   description="Sampling box (m s-1, deg); keys not given take the proposal's "
                                               "default: Table 6-1 for shell, +-4.5 sigma for mixture and gnc.")
    oversampling_factor: float = field(
        4.0, unit="1", gt=1,
        description="Eq. 6.11 n >> 2^k is read as n >= oversampling_factor * 2^k; fewer samples log a warning.")

    @model_validator(mode="before")
    @classmethod
    def _proposal_box(cls, data):
        """Keys of ``ranges`` not given take the proposal's default box (Table 6-1 for the shell)."""
        if isinstance(data, dict) and data.get("proposal") == "shell":
            ranges = data.get("ranges") or {}
            if hasattr(ranges, "model_dump"):
                ranges = ranges.model_dump()
            data = {**data, "ranges": {**TABLE_6_1_RANGES, **ranges}}
        return data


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
