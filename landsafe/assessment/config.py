"""Configuration of the failure maps and of the safety assessment (thesis 8.2, 8.4)."""

from __future__ import annotations

from pydantic import model_validator

from landsafe.schema import StrictModel, field


class FailureModelSources(StrictModel):
    """Which failure-model group (results/failure_models/{group}.json) feeds each failure mode.

    Defaults are the RLL analysis of 8.2: the group of 4 m crater cases RLL-S15..S35-C40-R-L for
    instability and strokes (8.2.1, 8.2.2), whose ground-contact model is the clearance of its
    flat granular-soil case RLL-S00-F-S-L (8.2.3, Table 8-6).
    """

    instability: str = field("RLL-C40-R-L", unit="1", min_length=1,
                             description="Group whose `instability` P_fail(slope) CDF is mapped (eq. 8.1, Table 8-4).")
    ground_contact: str = field(
        "RLL-C40-R-L", unit="1", min_length=1,
        description="Group whose `ground_contact` clearance N(mu, sigma^2) is used (eq. 8.4, Table 8-6); the "
                    "statistics stage fills it from the group's `clearance_case` (8.2.3: RLL-S00-F-S-L).")
    primary_stroke: str = field("RLL-C40-R-L", unit="1", min_length=1,
                                description="Group whose primary-stroke trend is mapped at S_ub (eq. 8.3, Table 8-5).")
    secondary_compression: str = field("RLL-C40-R-L", unit="1", min_length=1,
                                       description="Group whose secondary-compression trend is mapped at S_ub (eq. 8.3).")
    secondary_tension: str = field("RLL-C40-R-L", unit="1", min_length=1,
                                   description="Group whose secondary-tension trend is mapped at S_lb (eq. 8.3).")


class AssessmentConfig(StrictModel):
    """Which lander and failure models are assessed, and the map classes of Fig. 8-9."""

    lander: str = field("RLL", unit="1", description="Lander (key of `landers`) whose failure models are mapped.")
    failure_models: FailureModelSources = field(
        FailureModelSources, unit="1", description="Failure-model group per failure mode (8.2).")
    confidence: float = field(
        0.95, unit="1", gt=0, lt=1,
        description="Confidence of the slope bounds S_ub/S_lb (eq. 8.2), used as the one-sided "
                    "Student-t quantile t_{confidence; eta-1} (8.2.1 example: 0.95 -> t = 1.72 at eta = 20).")
    class_thresholds: list[float] = field(
        lambda: [0.005, 0.010], unit="1", min_length=1,
        description="Upper class limits of P_fail for the map classes (Fig. 8-9: <= 0.005, <= 0.010, > 0.010).")
    sites: list[str] | None = field(
        None, unit="1", description="Sites (keys of `sites`) to assess; null = every configured site.")
    plot_dpi: int = field(150, unit="1", gt=0, le=600, description="Resolution of the PNG overlays.")

    @model_validator(mode="after")
    def _thresholds_increasing(self) -> "AssessmentConfig":
        th = self.class_thresholds
        if any(not 0 < t < 1 for t in th) or any(b <= a for a, b in zip(th, th[1:])):
            raise ValueError(f"class_thresholds must increase strictly within (0, 1), got {th}")
        return self
