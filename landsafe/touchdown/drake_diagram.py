"""The Drake engine's diagram: a discrete SAP ``MultibodyPlant`` of the lander with footpad bodies
and Drake contact geometry, the terrain as collision geometry, and ``AbsorberForces``.

Plant (built from the spec like ``plant.py``, with its frames, joints and inertias): the platform
on a free joint; per leg the upper tube on a universal joint at the primary attachment, the lower
tube on a prismatic joint along the strut axis (coordinate = primary stroke, + compression; a
joint limit at 0 is the deployed end stop), and -- unlike ``plant.py``, which lumps the pad into
the lower tube -- the footpad as its own body (``leg.footpad.mass``, the Table 3-1 solid
cylinder of Annex A2) on a ball joint at the lower tube's end, its top face on the joint. The
bodies are those of ``landsafe.lander.mass_properties.body_list``, so the total mass is Table
5-1's and the masses, COM and inertia in the deployed pose equal ``plant.py``'s.

Contact (Drake's own): the pad is a compliant-hydroelastic cylinder (radius r_Pad, height L of
the spec) whose pressure field gives the flat pad a distributed patch (a point contact on a
flat disc rocks between rim points); its hydroelastic modulus is set so that the flat-on-flat
stiffness equals ``TouchdownConfig.contact_stiffness``, and its dissipation (relaxation time) to
the compiled loop's ``contact_damping_ratio`` of critical for the lower strut + pad mass.
Terrain: the tilted plane as a rigid half space; the drop tests' obstacle (``terrain.Obstacle``)
as a rigid box kerb of finite depth ``Obstacle.depth`` downhill and width ``kerb_width`` across,
its uphill face where ``Obstacle.distance`` puts it, ``Obstacle.height`` tall normal to the
ramp. Coulomb friction mu on both (Drake's SAP friction, regularised by the solver).
Height-field terrains (craters, boulders, DTMs) and granular soil are not modelled: a clear
``ValueError`` names them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.geometry import (AddCompliantHydroelasticProperties, AddContactMaterial, AddRigidHydroelasticProperties,
                              Box, Cylinder, HalfSpace, ProximityProperties)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction, MultibodyPlantConfig
from pydrake.multibody.tree import BallRpyJoint, FixedOffsetFrame, PrismaticJoint, UniversalJoint
from pydrake.systems.framework import DiagramBuilder

from landsafe.lander.mass_properties import body_list
from landsafe.lander.spec import LanderSpec
from landsafe.touchdown.absorber_forces import AbsorberForces
from landsafe.touchdown.bending_rod import BendingRodParams
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.engine_thrust import EngineParams
from landsafe.touchdown.footpad_contact import critical_damping
from landsafe.touchdown.honeycomb import HoneycombParams
from landsafe.touchdown.plant import (C_PB, L_HIP, L_JLOW, L_JUNC, L_LEN, L_RPF, L_SECA, L_SECB, L_SECL,
                                      _composite, _spatial_inertia, build_model)
from landsafe.touchdown.terrain import Terrain

_KERB_EMBED = 0.10      # m: the kerb box reaches this far below the ramp surface (no edge to catch)
_PAD_JOINT_DAMPING = 0.1  # N m s: small loss in the pad ball joint (keeps the pad's free spin bounded)
_RESOLUTION = 1.0        # pad mesh edge length / pad radius (hydroelastic tessellation; a finer mesh
                         # multiplies the SAP constraints -- 3 ms a step at 0.13 -- and moved peak strokes < 1 %)


@dataclass
class LanderDiagram:
    """The built diagram and the handles the engine reads."""

    diagram: object
    plant: object
    absorbers: AbsorberForces
    platform: object
    pads: list            # pad bodies
    pad_joints: list      # BallRpyJoint per leg
    pad_parent_frames: list
    stroke_q: list
    geometry_kind: dict   # GeometryId -> ("ground" | "kerb", leg index or None) for the pads: ("pad", i)
    time_step: float


def check_supported(terrain: Terrain, soil) -> None:
    """ValueError naming what the Drake engine does not model (module docstring)."""
    if soil is not None:
        raise ValueError("touchdown.engine = 'drake' models rigid ground only; granular soil (soil 'S', the "
                         "Bendix law of bendix_soil.py) needs touchdown.engine = 'compiled'")
    if terrain.features or terrain.dtm is not None:
        raise ValueError("touchdown.engine = 'drake' models planes and the drop-test kerb only; height-field "
                         "terrain (crater/boulder features or a DTM) needs touchdown.engine = 'compiled'")


def build_diagram(spec: LanderSpec, terrain: Terrain, g: float, mu: float, settings: TouchdownConfig) -> LanderDiagram:
    """The diagram of ``spec`` on ``terrain`` (module docstring); ``g`` [m s-2], ``mu`` pad friction."""
    dt = settings.drake_time_step
    model = build_model(spec)  # the compiled plant's packed geometry: hips, strut frames, secondary struts
    builder = DiagramBuilder()
    config = MultibodyPlantConfig(time_step=dt, discrete_contact_approximation="sap",
                                  contact_model="hydroelastic_with_fallback")
    plant, scene_graph = AddMultibodyPlant(config, builder)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -g])

    bodies = {name: (m, C_PB @ c, C_PB @ i_c @ C_PB.T) for name, m, c, i_c in body_list(spec)}
    n = spec.n_legs
    leg_names = {f"leg{i + 1}_{k}" for i in range(n) for k in ("upper_tube", "lower_tube", "footpad")}
    platform = plant.AddRigidBody("platform", _spatial_inertia(*_composite(
        [v for k, v in bodies.items() if k not in leg_names])))
    pad = spec.leg.footpad
    lower_pad_mass = model.lower_mass
    k_contact = settings.contact_stiffness
    c_contact = critical_damping(k_contact, lower_pad_mass, settings.contact_damping_ratio)
    pad_props = _pad_properties(pad, k_contact, c_contact, mu)

    legs, pads, pad_joints, pad_frames, stroke_joints, geometry_kind = [], [], [], [], [], {}
    for i in range(n):
        row = model.legs[i]
        hip = row[L_HIP:L_HIP + 3]
        r_pf = row[L_RPF:L_RPF + 9].reshape(3, 3)
        strut = row[L_LEN]

        def in_f(name, origin=hip):
            m, c, i_c = bodies[name]
            return m, r_pf.T @ (c - origin), r_pf.T @ i_c @ r_pf

        upper = plant.AddRigidBody(f"upper_{i + 1}", _spatial_inertia(*in_f(f"leg{i + 1}_upper_tube")))
        lower = plant.AddRigidBody(f"lower_{i + 1}", _spatial_inertia(*in_f(f"leg{i + 1}_lower_tube")))
        # pad frame: origin at the pad joint, axes of the platform frame P (pad horizontal when deployed)
        m_pad, c_pad, i_pad = bodies[f"leg{i + 1}_footpad"]
        joint_p = hip - strut * r_pf[:, 2]
        pad_body = plant.AddRigidBody(f"pad_{i + 1}", _spatial_inertia(m_pad, c_pad - joint_p, i_pad))
        hip_frame = plant.AddFrame(FixedOffsetFrame(f"hip_{i + 1}", platform.body_frame(),
                                                    RigidTransform(RotationMatrix(r_pf), hip)))
        plant.AddJoint(UniversalJoint(f"hip_joint_{i + 1}", hip_frame, upper.body_frame(), 0.0))
        stroke = plant.AddJoint(PrismaticJoint(f"stroke_{i + 1}", upper.body_frame(), lower.body_frame(),
                                               [0.0, 0.0, 1.0]))
        stroke.set_position_limits([0.0], [math.inf])  # deployed end stop (s >= 0)
        pad_parent = plant.AddFrame(FixedOffsetFrame(f"pad_socket_{i + 1}", lower.body_frame(),
                                                     RigidTransform(RotationMatrix(r_pf.T), [0.0, 0.0, -strut])))
        pad_joint = plant.AddJoint(BallRpyJoint(f"pad_joint_{i + 1}", pad_parent, pad_body.body_frame(),
                                                _PAD_JOINT_DAMPING))
        gid = plant.RegisterCollisionGeometry(pad_body, RigidTransform([0.0, 0.0, -pad.thickness / 2.0]),
                                              Cylinder(pad.radius, pad.thickness), f"pad_{i + 1}", pad_props)
        geometry_kind[gid] = ("pad", i)
        on_lower = row[L_JLOW] != 0.0
        legs.append({"stroke_q": None, "stroke_v": None, "knee_body": lower if on_lower else upper,
                     "upper_body": upper, "knee": np.array([0.0, 0.0, -row[L_JUNC]]),
                     "sec": np.array([row[L_SECA:L_SECA + 3], row[L_SECB:L_SECB + 3]]),
                     "sec_length": row[L_SECL:L_SECL + 2].copy()})
        pads.append(pad_body)
        pad_joints.append(pad_joint)
        pad_frames.append(pad_parent)
        stroke_joints.append(stroke)

    ground_props = _rigid_properties(2.0 * k_contact, c_contact / k_contact, mu)
    n_ramp = terrain.plane_normal
    gid = plant.RegisterCollisionGeometry(plant.world_body(), HalfSpace.MakePose(n_ramp, np.zeros(3)), HalfSpace(),
                                          "ground", ground_props)
    geometry_kind[gid] = ("ground", None)
    if terrain.obstacle is not None:
        gid = plant.RegisterCollisionGeometry(plant.world_body(), _kerb_pose(terrain),
                                              Box(terrain.obstacle.depth, kerb_width(spec), terrain.obstacle.height + _KERB_EMBED),
                                              "kerb", _rigid_properties(2.0 * k_contact, c_contact / k_contact, mu))
        geometry_kind[gid] = ("kerb", None)
    plant.Finalize()
    if not (platform.floating_positions_start() == 0 and platform.floating_velocities_start_in_v() == 0):
        raise RuntimeError("Drake engine plant layout: the floating platform must come first in q and v")
    for leg, joint in zip(legs, stroke_joints):
        leg["stroke_q"] = joint.position_start()
        leg["stroke_v"] = joint.velocity_start()

    engine = EngineParams.from_spec(spec.engine, model.total_mass, g)
    absorbers = builder.AddSystem(AbsorberForces(
        plant, platform, legs, HoneycombParams.from_spec(spec.primary_absorber),
        BendingRodParams.from_spec(spec.secondary_absorber),
        critical_damping(spec.primary_absorber.stiffness, lower_pad_mass, settings.strut_damping_ratio),
        spec.primary_absorber.friction if settings.strut_friction else 0.0, settings.v_reg, lower_pad_mass,
        engine, dt))
    builder.Connect(plant.get_state_output_port(), absorbers.get_input_port(0))
    builder.Connect(plant.get_contact_results_output_port(), absorbers.get_input_port(1))
    builder.Connect(absorbers.get_output_port(0), plant.get_applied_generalized_force_input_port())
    builder.Connect(absorbers.get_output_port(1), plant.get_applied_spatial_force_input_port())
    diagram = builder.Build()
    return LanderDiagram(diagram, plant, absorbers, platform, pads, pad_joints, pad_frames,
                         [leg["stroke_q"] for leg in legs], geometry_kind, dt)


def kerb_width(spec: LanderSpec) -> float:
    """Width of the kerb across the downhill direction [m]: the footprint diameter plus a pad
    diameter (covers the leading pads of the 2-2 and 1-2-1 modes)."""
    return spec.footprint_diameter + 2.0 * spec.leg.footpad.radius


def _kerb_pose(terrain: Terrain) -> RigidTransform:
    """Pose of the kerb box: x downhill along the ramp, z along the ramp normal, uphill face at
    ``Obstacle.distance`` (the compiled loop's face plane), top ``Obstacle.height`` above the ramp."""
    ob = terrain.obstacle
    down = terrain.downhill
    nrm = terrain.plane_normal
    c, s = math.cos(terrain.downhill_azimuth), math.sin(terrain.downhill_azimuth)
    face = np.array([ob.distance * c, ob.distance * s, -ob.distance * math.tan(terrain.slope)])
    centre = face + 0.5 * ob.depth * down + 0.5 * (ob.height - _KERB_EMBED) * nrm
    rot = np.column_stack([down, np.cross(nrm, down), nrm])
    return RigidTransform(RotationMatrix(rot), centre)


def _pad_properties(pad, k_contact: float, c_contact: float, mu: float) -> ProximityProperties:
    """Compliant hydroelastic pad: Drake's cylinder pressure field rises linearly from the surface
    to the medial axis, at depth min(r, L/2) = L/2 for a pad; a flat penetration delta gives
    p = E delta / (L/2) over pi r^2, so E = k (L/2) / (pi r^2) makes the flat stiffness k."""
    props = ProximityProperties()
    modulus = k_contact * (pad.thickness / 2.0) / (math.pi * pad.radius ** 2)
    AddCompliantHydroelasticProperties(_RESOLUTION * pad.radius, modulus, props)
    AddContactMaterial(dissipation=c_contact / k_contact, point_stiffness=2.0 * k_contact,
                       friction=CoulombFriction(mu, mu), properties=props)
    props.AddProperty("material", "relaxation_time", c_contact / k_contact)
    return props


def _rigid_properties(point_stiffness: float, dissipation: float, mu: float) -> ProximityProperties:
    props = ProximityProperties()
    AddRigidHydroelasticProperties(props)
    AddContactMaterial(dissipation=dissipation, point_stiffness=point_stiffness,
                       friction=CoulombFriction(mu, mu), properties=props)
    props.AddProperty("material", "relaxation_time", dissipation)
    return props
