"""Configuration of the landing dispersion and of the HDA model (thesis 8.3, Table 8-7)."""

from __future__ import annotations

from typing import Literal

from pydantic import model_validator

from landsafe.schema import StrictModel, field


class HdaGate(StrictModel):
    """One observation-and-decision gate (Annex A5 eq. 7; Table 8-7 items 5, 8, 10)."""

    altitude: float = field(1000.0, unit="m", description="Height above the surface at the gate (8.3: 1000 m).", gt=0)
    lidar_fov: float = field(20.0, unit="deg", description="Full cone angle of the LIDAR field of view (Table 8-7 item 5).",
                             gt=0, lt=180)
    camera_fov: float = field(60.0, unit="deg",
                              description="Full cone angle of the navigation camera field of view (Table 8-7 item 8).",
                              gt=0, lt=180)
    divert_range: float = field(170.0, unit="m",
                                description="Omnidirectional divert distance capability (Table 8-7 item 10).", ge=0)


class ScoreWeights(StrictModel):
    """Weights of eq. 8.10."""

    slope: float = field(0.25, unit="1", description="w_s of eq. 8.10 (weighs slope / max slope; with the joint "
                                                    "normalisation: per deg).", ge=0)
    roughness: float = field(0.5, unit="1", description="w_r of eq. 8.10 (weighs |roughness| / max; joint: per m).", ge=0)
    illumination: float = field(0.25, unit="1", description="w_l of eq. 8.10 (weighs (255 - I) / max; joint: per DN).",
                                ge=0)

    def as_tuple(self) -> tuple[float, float, float]:
        return (self.slope, self.roughness, self.illumination)


class EncounterThresholds(StrictModel):
    """Abscissae of the encounter curves (Fig. 8-14) and the values quoted in 8.3."""

    slope_step: float = field(0.5, unit="deg", description="Step of the slope thresholds of encounter.csv.", gt=0)
    roughness_step: float = field(0.05, unit="m", description="Step of the roughness thresholds of encounter.csv.", gt=0)
    illumination_step: float = field(1.0, unit="1", description="Step (8-bit DN) of the illumination thresholds.", gt=0)
    quoted_slope: float = field(5.0, unit="deg", description="Slope quoted in summary.json: P(slope >= x) (8.3: 5 deg).")
    quoted_roughness: float = field(0.5, unit="m",
                                    description="Roughness quoted in summary.json: P(roughness >= x) (8.3: 0.5 m).")
    quoted_illumination: float = field(5.0, unit="1",
                                       description="Illumination (DN) quoted in summary.json: P(I > x) (8.3: 5).")


class DispersionConfig(StrictModel):
    """Navigation dispersion and hazard detection and avoidance (Table 8-7)."""

    cell_size: float = field(5.0, unit="m", description="Edge of a landing-zone grid cell.", gt=0)
    ground_track_azimuth: float = field(180.0, unit="deg",
                                        description="Ground-track azimuth, clockwise from grid north (Table 8-7 item 1).")
    aim_offset: tuple[float, float] = field((0.0, 0.0), unit="m",
                                            description="Mean of the initial dispersion (east, north) relative to the "
                                                        "landing-zone centre (Table 8-7 item 2).")
    along_track_3sigma: float = field(360.0, unit="m", description="Along-track 3-sigma error at high gate (Table 8-7 item 3).",
                                      gt=0)
    cross_track_3sigma: float = field(240.0, unit="m", description="Cross-track 3-sigma error at high gate (Table 8-7 item 4).",
                                      gt=0)
    gates: list[HdaGate] = field(lambda: [HdaGate()], unit="1",
                                 description="Decision gates in flight order (eq. 7); empty = no HDA (p1 = p0).")
    slope_error: float = field(2.5, unit="deg", description="Slope determination error bound (Table 8-7 item 6).", ge=0)
    roughness_error: float = field(0.35, unit="m", description="Roughness determination error bound (Table 8-7 item 7).", ge=0)
    illumination_error: float = field(5.0, unit="1", description="Shadow determination error bound, DN (Table 8-7 item 9).",
                                      ge=0)
    score_weights: ScoreWeights = field(ScoreWeights, unit="1", description="Weights of the score, eq. 8.10.")
    score_normalisation: Literal["joint", "per_term"] = field(
        "per_term", unit="1",
        description="Normalisation of eq. 8.10: per_term (each hazard divided by its largest value on the zone; "
                    "reproduces the outcome of 8.3) or joint (as printed: one divisor for terms in deg, m and DN, "
                    "which lets the DN term dominate); docs/dispersion.md.")
    decision_method: Literal["greedy", "exact", "approximate", "hybrid"] = field(
        "exact", unit="1",
        description="HDA decision model: greedy (A5 eq. 9), exact (A5 eq. 15 evaluated in polynomial time), "
                    "approximate (eq. 16-19) or hybrid (eq. 22-23).")
    lambda_break: int = field(10, unit="1", description="Exactly computed alternatives of the hybrid method (eq. 22).", ge=1)
    encounter: EncounterThresholds = field(EncounterThresholds, unit="1",
                                           description="Encounter-curve thresholds (Fig. 8-14).")

    @model_validator(mode="after")
    def _weights_not_all_zero(self) -> "DispersionConfig":
        if sum(self.score_weights.as_tuple()) <= 0:
            raise ValueError("dispersion.score_weights: at least one weight must be > 0")
        return self
