"""Configuration of the post-processing: GNC dispersions and statistics (thesis 6.3).

The GNC dispersions (post-processing columns of Table 6-1) are read only by post-processing
rules, so changing them re-weights existing simulations without re-running any (6.3.1).
Units at this edge: m s-1 for velocities, deg for angles; ``landsafe.stats.weights`` converts
to SI.
"""

from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import Field, model_validator

from landsafe.schema import StrictModel, field

_UNIT = "as the variable: m s-1 (velocities) or deg (angles)"


class NormalDispersion(StrictModel):
    """Gaussian dispersion N(mean, (three_sigma/3)^2)."""

    distribution: Literal["normal"] = field("normal", unit="1", description="Distribution family.")
    mean: float = field(0.0, unit=_UNIT, description="Mean value mu.")
    three_sigma: float = field(1.0, unit=_UNIT, description="Three standard deviations (Table 6-1 states 3 sigma).", gt=0)


class RayleighDispersion(StrictModel):
    """Rayleigh dispersion with scale parameter sigma = three_sigma/3 (Table 6-1, v_h).

    The magnitude of a bivariate isotropic Gaussian of per-axis std sigma (6.3.1); Table 6-1's
    "3 sigma = 1.0" is read as three times this scale parameter.
    """

    distribution: Literal["rayleigh"] = field("rayleigh", unit="1", description="Distribution family.")
    three_sigma: float = field(1.0, unit=_UNIT, description="Three times the Rayleigh scale parameter sigma.", gt=0)


class UniformDispersion(StrictModel):
    """Uniform dispersion U(lower, upper)."""

    distribution: Literal["uniform"] = field("uniform", unit="1", description="Distribution family.")
    lower: float = field(-180.0, unit=_UNIT, description="Lower bound a_lb.")
    upper: float = field(180.0, unit=_UNIT, description="Upper bound a_ub.")

    @model_validator(mode="after")
    def _ordered(self) -> "UniformDispersion":
        if not self.upper > self.lower:
            raise ValueError(f"upper ({self.upper}) must exceed lower ({self.lower})")
        return self


Dispersion = Annotated[Union[NormalDispersion, RayleighDispersion, UniformDispersion],
                       Field(discriminator="distribution")]


class GncConfig(StrictModel):
    """Touchdown-condition distributions of the GNC system (Table 6-1, post-processing).

    The weights p / q of eq. 6.8 take p as the product of these densities (eq. 6.17), truncated
    to the sampling box ``sampling.ranges``; the GNC mass outside the box is added to every upper
    bound. The same model is the proposal's design law ``sampling.design_gnc``.
    """

    v_vertical: Dispersion = field(lambda: NormalDispersion(mean=2.0, three_sigma=1.0), unit="m s-1",
                                   description="Vertical touchdown velocity v_v (Table 6-1: Gaussian, mu=2.0, 3 sigma=1.0).")
    v_horizontal: Dispersion = field(lambda: RayleighDispersion(three_sigma=1.0), unit="m s-1",
                                     description="Horizontal touchdown velocity v_h (Table 6-1: Rayleigh, 3 sigma=1.0).")
    azimuth: Dispersion = field(lambda: UniformDispersion(lower=-180.0, upper=180.0), unit="deg",
                                description="Ground-track azimuth chi (Table 6-1: uniform -180..180).")
    roll: Dispersion = field(lambda: UniformDispersion(lower=-180.0, upper=180.0), unit="deg",
                             description="Roll attitude Phi about the vertical axis (Table 6-1: uniform -180..180).")
    pitch: Dispersion = field(lambda: NormalDispersion(mean=0.0, three_sigma=5.0), unit="deg",
                              description="Pitch attitude Theta (Table 6-1: Gaussian, mu=0, 3 sigma=5).")
    yaw: Dispersion = field(lambda: NormalDispersion(mean=0.0, three_sigma=5.0), unit="deg",
                            description="Yaw attitude Psi (Table 6-1: Gaussian, mu=0, 3 sigma=5).")


class StatisticsConfig(StrictModel):
    """Confidence levels and fitting options (thesis 6.3)."""

    confidence: float = field(0.95, unit="1", description="Confidence level of the bounds (eq. 6.10).", gt=0, lt=1)
    bound_sample_size: Literal["event", "n", "ess"] = field(
        "event", unit="1",
        description="Bound rule (docs/statistics.md, Bounds): event = Clopper-Pearson on the event's own "
                    "effective size n* (Korn-Graubard, at most N) with failures, w_max (1 - (1-c)^(1/N)) without "
                    "(default); n = the thesis's eq. 6.10 on N (with Clopper-Pearson on N where it collapses), "
                    "for thesis comparisons; ess = the same on Kish's ESS (earlier reading, for comparison).")
    failed_runs: Literal["count_as_failure", "exclude"] = field(
        "count_as_failure", unit="1",
        description="Failed (diverged) simulations: counted as exceeding every limit (conservative) or excluded.")
    instability_family: Literal["lognormal", "weibull", "best"] = field(
        "lognormal", unit="1",
        description="Family of the P_instable(slope) curve (6.3.2: lognormal); 'best' = higher QQ correlation.")
    failure_model_bound: Literal["nominal", "upper95"] = field(
        "upper95", unit="1",
        description="Which P_fail points the failure models are fitted to (8.2 uses the confidence bound).")
    min_fit_points: int = field(3, unit="1", description="Fewest usable (0 < p < 1) points for a P_fail(slope) fit.", ge=2)
    max_untested_mass: float = field(
        0.02, unit="1", ge=0, le=1,
        description="Warn when the GNC probability mass outside the sampled ranges exceeds this (6.3.1).")
    curve_fit: Literal["mle", "qq95"] = field(
        "mle", unit="1",
        description="P_fail(slope) curves: weighted maximum likelihood over all touchdowns of a group with a "
                    "bootstrap band (SPEC-INDEX 6.2/6.10), or the thesis's QQ regression on the per-case nominal "
                    "and 95 % points (Tables 6-4, 6-5).")
    curve_bootstrap_samples: int = field(
        400, unit="1", ge=20,
        description="Bootstrap resamples (touchdowns within each case) of the 95 % band of an MLE curve.")
    curve_bootstrap_seed: int = field(
        20261224, unit="1", ge=0,
        description="Seed of the bootstrap (with the group and mode names): the band is deterministic.")
