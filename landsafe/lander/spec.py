"""Lander specification: bodies, leg geometry, absorbers, limits (thesis 2.3, 3.2-3.3, Annex A2).

A spec file (``config/landers/*.yaml``) describes one legged lander in its deployed,
unstroked configuration, SI units throughout (m, kg, N, Pa, s; angles in deg at this edge).

Body frame (SPEC-INDEX, Fig. 4-2): origin at the centre of the platform's lower baseplate,
x vertical (thrust axis, up), y towards leg 1, z = x cross y. Leg i (i = 1..n) lies in the
half-plane at azimuth theta_i = (i - 1) 360/n deg measured from +y towards +z; its radial unit
vector is e_r = (0, cos theta_i, sin theta_i). Leg points are given as (height x, radial r)
in that plane, secondary-strut attachments additionally with an azimuth offset +-delta.

Leg model (Fig. 3-1, Fig. 2-2): the primary strut's upper tube is jointed to the platform at
``primary_attachment`` and extends ``upper_tube.length`` along the strut axis towards the pad;
the lower tube slides in it (prismatic joint), its lower end at ``footpad_joint``; the footpad
hangs below that joint (pad top-face centre at the joint, horizontal when deployed). Two
secondary struts per leg run from the platform (``secondary_attachment``, azimuth +-delta) to
the junction on the primary strut at ``junction_distance`` along the strut axis: from the
primary attachment (on the upper tube) for a cantilever leg, from the footpad joint (on the
lower tube) for an inverted tripod.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal

from pydantic import ValidationError, model_validator

from landsafe.numerics import left_sum
from landsafe.schema import StrictModel, field, read_yaml_mapping


class PlatformBody(StrictModel):
    """A rigid platform element as a Table 3-1 primitive, axes parallel to the body frame."""

    name: str = field(unit="1", description="Body name (Annex A2 column).")
    shape: Literal["tube", "cuboid"] = field(
        unit="1", description="Table 3-1 primitive: hollow/solid cylinder about body x, or cuboid.")
    mass: float = field(unit="kg", description="Mass of ONE copy (Annex A2 'm').", gt=0)
    outer_radius: float = field(0.0, unit="m", description="Tube outer radius R_a (Annex A2).", ge=0)
    inner_radius: float = field(0.0, unit="m", description="Tube inner radius R_i (0 = solid).", ge=0)
    length: float = field(unit="m", description="Tube length / cuboid edge along body x (Annex A2 'L').", gt=0)
    width: float = field(0.0, unit="m", description="Cuboid edge along body y (Annex A2 'W').", ge=0)
    height: float = field(0.0, unit="m", description="Cuboid edge along body z (Annex A2 'H').", ge=0)
    positions: list[tuple[float, float, float]] = field(
        unit="m", description="Centre (x, y, z) of each copy in the body frame.", min_length=1)

    @model_validator(mode="after")
    def _dimensions(self) -> "PlatformBody":
        if self.shape == "tube" and not self.outer_radius > self.inner_radius:
            raise ValueError(f"body {self.name!r}: tube needs outer_radius > inner_radius")
        if self.shape == "cuboid" and not (self.width > 0 and self.height > 0):
            raise ValueError(f"body {self.name!r}: cuboid needs width > 0 and height > 0")
        return self


class Tube(StrictModel):
    """A leg tube (Table 3-1 tubular primitive) along its member axis."""

    outer_radius: float = field(unit="m", description="Outer radius R_a (Annex A2).", gt=0)
    inner_radius: float = field(unit="m", description="Inner radius R_i (Annex A2).", ge=0)
    length: float = field(unit="m", description="Length L (Annex A2).", gt=0)
    mass: float = field(unit="kg", description="Mass m (Annex A2), fittings included (3.3.1).", gt=0)

    @model_validator(mode="after")
    def _wall(self) -> "Tube":
        if not self.inner_radius < self.outer_radius:
            raise ValueError(f"inner_radius {self.inner_radius} m must be below outer_radius {self.outer_radius} m "
                             "(a tube wall of positive thickness)")
        return self


class LegPoint(StrictModel):
    """A point in the leg's plane: height x above the baseplate and radial distance r."""

    height: float = field(unit="m", description="Body-frame x (vertical) of the point.")
    radial: float = field(unit="m", description="Distance from the body x axis.", ge=0)


class SecondaryAttachment(StrictModel):
    """Platform end of the two secondary struts of a leg."""

    height: float = field(unit="m", description="Body-frame x of both attachment points.")
    radial: float = field(unit="m", description="Distance of the points from the body x axis.", gt=0)
    azimuth_offset_deg: float = field(
        unit="deg", description="Azimuth of the points relative to the leg plane, +- this value.", gt=0, lt=90)


class Footpad(StrictModel):
    """Footpad disc (Table 3-1 solid cylinder) and its material (eq. 3.2)."""

    radius: float = field(unit="m", description="Pad radius r_Pad (Annex A2 'R_a').", gt=0)
    thickness: float = field(unit="m", description="Pad height (Annex A2 'L'); the joint sits on its top face.", gt=0)
    mass: float = field(unit="kg", description="Pad mass (Annex A2).", gt=0)
    youngs_modulus: float = field(70.0e9, unit="Pa", description="E_Pad of eq. 3.2 (aluminium alloy).", gt=0)
    poisson_ratio: float = field(0.33, unit="1", description="nu_Pad of eq. 3.2 (aluminium alloy).", ge=0, lt=0.5)
    friction_rigid: float = field(0.5, unit="1", description="Pad-to-rock Coulomb coefficient mu_R (eq. 3.3); the thesis gives no value (reading 0.5).", ge=0)
    friction_soil: float = field(0.5, unit="1", description="Pad-to-soil Coulomb coefficient (3.3.2.3, 'similar to eq. 3.3').", ge=0)


class Leg(StrictModel):
    """Geometry and bodies of one leg; all legs are identical (3.2)."""

    primary_attachment: LegPoint = field(unit="m", description="Joint of the upper tube to the platform.")
    footpad_joint: LegPoint = field(unit="m", description="Pad joint, deployed and unstroked.")
    upper_tube: Tube = field(unit="1", description="Upper primary-strut tube (Annex A2 'Leg').")
    lower_tube: Tube = field(unit="1", description="Lower primary-strut tube, the piston (Annex A2 'Primary Strut').")
    secondary_attachment: SecondaryAttachment = field(unit="1", description="Platform end of the secondary struts.")
    junction_distance: float = field(
        unit="m", description="Junction of the secondary struts on the primary axis: distance from the "
                              "primary attachment (cantilever) or from the footpad joint (inverted tripod).", gt=0)
    secondary_tube: Tube = field(unit="1", description="One secondary strut body (Annex A2 'Secondary Strut'), centred on its member.")
    footpad: Footpad = field(unit="1", description="Footpad.")


class HoneycombStage(StrictModel):
    """One honeycomb cartridge (Table 3-2)."""

    limit_force: float = field(unit="N", description="Crush force F_lim.", gt=0)
    stroke: float = field(unit="m", description="Crush stroke s_ps of the stage.", gt=0)


class PrimaryAbsorber(StrictModel):
    """Staged honeycomb primary-strut load limiter (3.3.2.1)."""

    stiffness: float = field(unit="N m-1", description="Elastic stiffness k_ps of the combined stages.", gt=0)
    stages: list[HoneycombStage] = field(unit="1", description="Stages in engagement order (increasing F_lim).", min_length=1)
    friction: float = field(0.35, unit="1", description="Guide-bushing friction mu_PS (eq. 3.8, 3.3.2.4).", ge=0)

    @model_validator(mode="after")
    def _increasing(self) -> "PrimaryAbsorber":
        forces = [s.limit_force for s in self.stages]
        if forces != sorted(forces):
            raise ValueError(f"stages must engage in increasing limit_force order (stages[k].limit_force <= "
                             f"stages[k + 1].limit_force), got {forces} N")
        return self

    @property
    def total_stroke(self) -> float:
        """Crush stroke of all stages together [m] (3.3.2.1)."""
        return left_sum(s.stroke for s in self.stages)


class SecondaryAbsorber(StrictModel):
    """Bending-rod secondary-strut load limiter (3.3.2.2): F_t = a e^(b p) + c, F_c = a e^(b p)."""

    stiffness: float = field(unit="N m-1", description="Elastic stiffness k_ss.", gt=0)
    tension_a: float = field(unit="N", description="Tension yield law F_t(p) = a exp(b p) + c: a.", gt=0)
    tension_b: float = field(unit="m-1", description="Tension yield law: b.")
    tension_c: float = field(unit="N", description="Tension yield law: c.", ge=0)
    compression_a: float = field(unit="N", description="Compression yield law |F_c(p)| = a exp(b p): a.", gt=0)
    compression_b: float = field(unit="m-1", description="Compression yield law: b.")


class Limits(StrictModel):
    """Functional stroke limits (3.4.3: S_PS,max, S_SS,max,tension, S_SS,max,compression)."""

    primary_stroke: float = field(unit="m", description="Maximum primary-strut stroke.", gt=0)
    secondary_tension: float = field(unit="m", description="Maximum secondary-strut extension.", gt=0)
    secondary_compression: float = field(unit="m", description="Maximum secondary-strut shortening (magnitude).", gt=0)


class Belly(StrictModel):
    """Belly envelope for ground clearance (3.4.2, Fig. 3-11): a horizontal disc."""

    height: float = field(unit="m", description="Body-frame x of the lowest structural point.")
    radius: float = field(unit="m", description="Radius of the envelope disc about the body x axis.", ge=0)


class Engine(StrictModel):
    """Main-engine thrust profile of eq. 3.9 (3.3.2.5); off by default."""

    enabled: bool = field(False, unit="1", description="Apply the thrust profile (off: unpropelled drop, chapter 5).")
    thrust: float | None = field(None, unit="N", description="F_THRUST before MECO; null = vehicle weight (hover).", gt=0)
    meco_delay: float = field(0.0, unit="s", description="t_DELAY = t_MECO - t_0 after first contact.", ge=0)
    decay_time: float = field(0.1, unit="s", description="Thrust decay time constant T_D.", gt=0)


class ReferenceProperties(StrictModel):
    """Published totals the model is checked against (Table 5-1 / Table 8-1)."""

    source: str = field(unit="1", description="Table the values come from.")
    mass: float = field(unit="kg", description="Total mass.")
    inertia: tuple[float, float, float] = field(unit="kg m2", description="I_xx, I_yy, I_zz about the COM.")
    com_height: float = field(unit="m", description="COM above the baseplate (x_COM) or above ground, see com_reference.")
    com_reference: Literal["baseplate", "ground"] = field(unit="1", description="Datum of com_height.")
    ground_clearance: float = field(unit="m", description="Static ground clearance on flat ground.")
    footprint_diameter: float = field(unit="m", description="Pad-centre circle diameter.")


class LanderSpec(StrictModel):
    """A legged lander (thesis 3.2 topology), deployed configuration; see module docstring."""

    name: str = field(unit="1", description="Lander name used in case names (e.g. 'LEM-4C', 'RLL').")
    description: str = field("", unit="1", description="Free text: variant and sources.")
    kinematics: Literal["cantilever", "inverted_tripod"] = field(
        unit="1", description="Leg kinematics (Fig. 2-2): secondary struts on the upper or on the lower tube.")
    n_legs: int = field(unit="1", description="Number of legs (3 or 4 for the LEM variants).", ge=3, le=8)
    platform: list[PlatformBody] = field(unit="1", description="Rigid platform elements (Annex A2).", min_length=1)
    leg: Leg = field(unit="1", description="Geometry of every leg.")
    primary_absorber: PrimaryAbsorber = field(unit="1", description="Primary-strut load limiter.")
    secondary_absorber: SecondaryAbsorber = field(unit="1", description="Secondary-strut load limiter.")
    limits: Limits = field(unit="1", description="Stroke limits.")
    belly: Belly = field(unit="1", description="Belly envelope.")
    engine: Engine = field(Engine, unit="1", description="Engine thrust (eq. 3.9), off by default.")
    reference: ReferenceProperties | None = field(None, unit="1", description="Published totals to check against.")

    @model_validator(mode="after")
    def _geometry(self) -> "LanderSpec":
        leg = self.leg
        a, p = leg.primary_attachment, leg.footpad_joint
        upper, lower = leg.upper_tube, leg.lower_tube
        strut = math.hypot(a.height - p.height, p.radial - a.radial)
        stroke = self.limits.primary_stroke
        if not p.height < a.height:
            raise ValueError(f"leg.footpad_joint.height {p.height} m must be below leg.primary_attachment.height "
                             f"{a.height} m")
        if lower.outer_radius > upper.inner_radius:
            raise ValueError(f"leg.lower_tube.outer_radius {lower.outer_radius} m exceeds leg.upper_tube.inner_radius "
                             f"{upper.inner_radius} m: the lower tube cannot slide in the upper one")
        if upper.length + lower.length <= strut:
            raise ValueError(f"leg tubes (leg.upper_tube.length {upper.length} + leg.lower_tube.length "
                             f"{lower.length} m) do not overlap over the strut length {strut:.4f} m")
        # at full stroke the strut is `stroke` shorter: neither tube may run into the far joint
        if strut - lower.length < stroke:
            raise ValueError(f"leg.lower_tube.length {lower.length} m leaves {strut - lower.length:.4f} m to the "
                             f"primary attachment, less than limits.primary_stroke {stroke} m (strut length "
                             f"{strut:.4f} m): the lower tube would hit the attachment joint")
        if upper.length > strut - stroke:
            raise ValueError(f"leg.upper_tube.length {upper.length} m exceeds the strut length at full stroke "
                             f"{strut - stroke:.4f} m ({strut:.4f} m - limits.primary_stroke {stroke} m): the upper "
                             f"tube would hit the footpad joint")
        if leg.junction_distance >= strut:
            raise ValueError(f"leg.junction_distance {leg.junction_distance} m >= strut length {strut:.4f} m")
        carrier, tube = (("upper_tube", upper) if self.kinematics == "cantilever" else ("lower_tube", lower))
        if leg.junction_distance > tube.length:
            raise ValueError(f"leg.junction_distance {leg.junction_distance} m exceeds leg.{carrier}.length "
                             f"{tube.length} m: the secondary struts of a {self.kinematics} leg join the {carrier}")
        crush = self.primary_absorber.total_stroke
        if stroke > crush * (1.0 + 1e-9):
            raise ValueError(f"limits.primary_stroke {stroke} m exceeds the honeycomb's crush stroke, the sum of "
                             f"primary_absorber.stages[*].stroke = {crush:.6g} m")
        if self.belly.height <= p.height - leg.footpad.thickness:
            raise ValueError(f"belly.height {self.belly.height} m is below the footpad soles "
                             f"({p.height - leg.footpad.thickness:.4f} m): no ground clearance")
        return self

    @property
    def footprint_diameter(self) -> float:
        """Diameter of the pad-centre circle d_FP [m] (Table 4-1), deployed."""
        return 2.0 * self.leg.footpad_joint.radial

    @property
    def ground_height(self) -> float:
        """Body-frame x of flat ground under the unstroked lander standing on it [m]."""
        return self.leg.footpad_joint.height - self.leg.footpad.thickness

    @property
    def ground_clearance(self) -> float:
        """Static ground clearance x_gc on flat ground [m] (Table 4-1): belly above the soles."""
        return self.belly.height - self.ground_height

    @property
    def strut_length(self) -> float:
        """Primary-strut length, attachment to pad joint, unstroked [m]."""
        a, p = self.leg.primary_attachment, self.leg.footpad_joint
        return math.hypot(a.height - p.height, p.radial - a.radial)

    @property
    def total_mass(self) -> float:
        """Sum of all body masses [kg]."""
        leg = self.leg
        per_leg = (leg.upper_tube.mass + leg.lower_tube.mass + 2 * leg.secondary_tube.mass
                   + leg.footpad.mass)
        return left_sum(b.mass * len(b.positions) for b in self.platform) + self.n_legs * per_leg


def read_lander_spec(path: str | Path) -> LanderSpec:
    """Read and validate a lander spec YAML file (the fields and their cross-field checks only;
    ``landsafe.lander.load_lander_spec`` adds the load-limiter design rule).

    Raises ValueError naming the file and the offending key path on a missing file, bad YAML
    or a schema violation.
    """
    path = Path(path)
    data = read_yaml_mapping(path, "lander spec")
    try:
        return LanderSpec.model_validate(data)
    except ValidationError as exc:
        problems = "; ".join(
            f"{'.'.join(str(p) for p in err['loc']) or '<root>'}: {err['msg']}"
            + (f" (got {err['input']!r})" if "input" in err and not isinstance(err["input"], dict) else "")
            for err in exc.errors())
        raise ValueError(f"lander spec {path}: {problems}") from exc
