"""A parametric Drake ``MultibodyPlant`` of a legged lander built from a ``LanderSpec`` (3.2, Fig. 3-1).

Topology (per leg, 3 or 4 legs, cantilever or inverted tripod, Fig. 2-2):

* ``platform`` -- free-floating rigid body (QuaternionFloatingJoint) carrying every platform
  element of Annex A2 and, rigidly at their deployed pose, the secondary-strut tubes (the struts
  are massless two-force members in the dynamics; their 1.5 kg each stays on the books exactly
  where ``landsafe.lander.mass_properties`` puts it, so the plant's mass, COM and inertia equal
  the analytic ones in the deployed pose);
* ``upper_i`` -- upper primary-strut tube on a UniversalJoint at the primary attachment (two
  rotations normal to the strut; spin about the strut axis carries no load and is not a DOF);
* ``lower_i`` -- lower tube plus footpad on a PrismaticJoint along the strut axis. Its coordinate
  is the primary stroke s_p (+ = compression). The pad is lumped into the lower tube: it sits on a
  ball joint and conforms to the ground, so the contact force acts at the pad joint with no
  rolling moment (a contact sphere on a free pad joint let the prototype roll and drift);
* two secondary struts from the platform to the junction on the upper tube (cantilever) or on
  the lower tube (inverted tripod), closing the kinematic loop as bending-rod force elements.

Frames. Drake platform frame P: origin at the baseplate centre, z along the thrust axis (up),
x towards leg 1, y = z cross x. It is the thesis body frame B of ``landsafe.lander`` (x up,
y to leg 1) with axes renamed: P_x = B_y, P_y = B_z, P_z = B_x. Hip frame F_i: origin at the
primary attachment, z from the pad joint towards the attachment, x horizontal and normal to the
leg plane. The upper tube frame coincides with F_i at zero joint angles; the lower tube frame
coincides with it at zero stroke and moves by +s along z.

The numerical description the simulator's kernel needs (points, masses, inertias, index layout) is packed
into :class:`LanderModel` arrays; ``build_model(spec)`` caches one model per spec so that a
campaign reuses it across thousands of calls.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (FixedOffsetFrame, PrismaticJoint, RotationalInertia, SpatialInertia,
                                    UniversalJoint)

from landsafe.lander.geometry import leg_points
from landsafe.lander.mass_properties import body_list
from landsafe.lander.spec import LanderSpec
from landsafe.numerics import left_sum, norm, product

# Body frame B (x up, y to leg 1, z = x cross y; the spec's geometry, leg 2 on +z) -> plant frame P
# (z up, x to leg 1): P = C_PB @ B.
C_PB = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
# Axes of the thesis's attitude angles and body rates (SPEC-INDEX "Sign convention"): x_T = x_B,
# y_T = y_B, z_T = -z_B, each angle and rate right-handed about its own axis. With the legs where
# Table 4-2 puts them (Phi = -45 deg: legs 1, 2 leading), only this mirrored z gives the thesis's
# q ~ r < 0 and Theta ~ Psi < 0 for the 2-2 downhill tilt of tests 1-2 and r < 0 for the trailing
# impact of test 3 (a right-handed z on +leg 2 gives q < 0 < r). omega_P = C_PT @ omega_T.
C_PT = C_PB @ np.diag([1.0, 1.0, -1.0])

# Column layout of LanderModel.legs (one row per leg, SI, plant frame P / hip frame F).
L_HIP, L_RPF, L_LEN, L_JUNC, L_JLOW, L_SECA, L_SECB, L_SECL = 0, 3, 12, 13, 14, 15, 18, 21
L_MU, L_CU, L_ML, L_CL = 23, 24, 27, 28
L_IU, L_IL = 31, 40           # rotational inertias about the COM in the tube frame, row-major 3x3
LEG_COLS = 49
# Column layout of LanderModel.index: positions then velocities of (universal q0, q1, stroke).
I_Q0, I_Q1, I_QS, I_V0, I_V1, I_VS = range(6)

_BELLY_RINGS = (1.0, 0.75, 0.5, 0.25)  # fractions of the belly radius sampled for clearance
_BELLY_POINTS_PER_RING = 24


def _b2p(vec) -> np.ndarray:
    return product(C_PB, vec)


def _composite(parts):
    """(mass, com, inertia about com) of parts given as (mass, com, inertia about own com)."""
    mass = left_sum(m for m, _, _ in parts)
    com = left_sum(m * c for m, c, _ in parts) / mass
    inertia = np.zeros((3, 3))
    for m, c, i_c in parts:
        d = c - com
        inertia += i_c + m * (product(d, d) * np.eye(3) - np.outer(d, d))
    return mass, com, inertia


def _spatial_inertia(mass: float, com, inertia_about_com) -> SpatialInertia:
    i = np.asarray(inertia_about_com, dtype=float)
    rot = RotationalInertia(i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2])
    return SpatialInertia.MakeFromCentralInertia(mass, np.asarray(com, dtype=float), rot)


def _hip_rotation(axis_p: np.ndarray) -> np.ndarray:
    """R_PF: columns are F's axes in P; z_F points from the pad joint to the attachment."""
    z = -axis_p / norm(axis_p)
    x = np.cross([0.0, 0.0, 1.0], axis_p)
    x /= norm(x)
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


@dataclass(eq=False)
class LanderModel:
    """A built plant plus the packed arrays the simulation kernel reads (see module docstring)."""

    spec: LanderSpec
    plant: MultibodyPlant
    context: object
    n_legs: int
    nq: int
    nv: int
    legs: np.ndarray            # (n, LEG_COLS) float, layout L_* above
    index: np.ndarray           # (n, 6) int, layout I_* above
    platform_mass: float
    platform_com: np.ndarray    # (3,) in P
    platform_inertia: np.ndarray  # (3, 3) about the platform COM, in P
    belly_points: np.ndarray    # (m, 3) in P
    foot_nominal: np.ndarray    # (n, 3) pad joints in P, deployed
    pad_radius: float
    pad_thickness: float
    lower_mass: float           # lower tube + pad [kg], the mass the contact carries
    total_mass: float

    def default_state(self) -> np.ndarray:
        """[q; v] of the deployed lander at rest with P = W (identity quaternion)."""
        x = np.zeros(self.nq + self.nv)
        x[0] = 1.0
        return x

    def mass_properties(self, x: np.ndarray | None = None):
        """(mass [kg], COM [m], inertia about the COM [kg m2]) of the plant in body frame B axes,
        with the platform at the origin, identity attitude (default: deployed, unstroked)."""
        state = self.default_state() if x is None else np.asarray(x, dtype=float)
        self.plant.SetPositionsAndVelocities(self.context, state)
        mass = self.plant.CalcTotalMass(self.context)
        com_w = self.plant.CalcCenterOfMassPositionInWorld(self.context)
        world = self.plant.world_frame()
        inertia = self.plant.CalcSpatialInertia(self.context, world, self._body_indices())
        i_com = inertia.Shift(com_w).CalcRotationalInertia().CopyToFullMatrix3()
        c_bp = C_PB.T
        return mass, product(c_bp, com_w), product(product(c_bp, i_com), c_bp.T)

    def _body_names(self) -> list[str]:
        return ["platform"] + [f"{kind}_{i + 1}" for i in range(self.n_legs) for kind in ("upper", "lower")]

    def _body_indices(self):
        return [self.plant.GetBodyByName(n).index() for n in self._body_names()]


def _spec_key(spec: LanderSpec) -> str:
    return hashlib.sha256(spec.model_dump_json().encode()).hexdigest()


_CACHE: dict[str, LanderModel] = {}


def build_model(spec: LanderSpec) -> LanderModel:
    """The plant and kernel arrays of ``spec``, built once per distinct spec (cached)."""
    key = _spec_key(spec)
    model = _CACHE.get(key)
    if model is None:
        model = _build(spec)
        _CACHE[key] = model
    return model


def _build(spec: LanderSpec, plant: MultibodyPlant | None = None, before_finalize=None) -> LanderModel:
    """``plant``: an empty plant to build into (default: a new one); ``before_finalize(plant, model_legs)``
    may register geometry (``landsafe.touchdown.animation``) before the plant is finalised."""
    plant = MultibodyPlant(0.0) if plant is None else plant
    # Unit gravity: generalised gravity forces scale linearly with g, so one plant serves every
    # gravity level (the simulator's kernel assembles them for GRAVITY[code]; tests compare).
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -1.0])
    bodies = {name: (m, _b2p(c), product(product(C_PB, i_c), C_PB.T)) for name, m, c, i_c in body_list(spec)}
    n = spec.n_legs
    leg_names = set()
    for i in range(n):
        leg_names.update({f"leg{i + 1}_upper_tube", f"leg{i + 1}_lower_tube", f"leg{i + 1}_footpad"})
    platform_parts = [v for k, v in bodies.items() if k not in leg_names]
    m_p, com_p, i_p = _composite(platform_parts)
    platform = plant.AddRigidBody("platform", _spatial_inertia(m_p, com_p, i_p))

    strut = spec.strut_length
    junction_d = spec.leg.junction_distance
    on_lower = spec.kinematics == "inverted_tripod"
    legs = np.zeros((n, LEG_COLS))
    index = np.zeros((n, 6), dtype=np.int64)
    joints = []
    foot_nominal = np.zeros((n, 3))
    lower_mass = 0.0
    for i, pts in enumerate(leg_points(spec)):
        hip = _b2p(pts.primary_attachment)
        axis = _b2p(pts.axis)
        r_pf = _hip_rotation(axis)
        x_pf = RigidTransform(RotationMatrix(r_pf), hip)
        r_fp = r_pf.T

        def in_f(name, origin=hip):
            m, c, i_c = bodies[name]
            return m, product(r_fp, c - origin), product(product(r_fp, i_c), r_pf)

        m_u, c_u, i_u = in_f(f"leg{i + 1}_upper_tube")
        m_l, c_l, i_l = _composite([in_f(f"leg{i + 1}_lower_tube"), in_f(f"leg{i + 1}_footpad")])
        lower_mass = m_l
        upper = plant.AddRigidBody(f"upper_{i + 1}", _spatial_inertia(m_u, c_u, i_u))
        lower = plant.AddRigidBody(f"lower_{i + 1}", _spatial_inertia(m_l, c_l, i_l))
        hip_frame = plant.AddFrame(FixedOffsetFrame(f"hip_{i + 1}", platform.body_frame(), x_pf))
        uj = plant.AddJoint(UniversalJoint(f"hip_joint_{i + 1}", hip_frame, upper.body_frame(), 0.0))
        pj = plant.AddJoint(PrismaticJoint(f"stroke_{i + 1}", upper.body_frame(), lower.body_frame(),
                                           [0.0, 0.0, 1.0]))
        joints.append((uj, pj))
        legs[i, L_HIP:L_HIP + 3] = hip
        legs[i, L_RPF:L_RPF + 9] = r_pf.reshape(-1)
        legs[i, L_LEN] = strut
        legs[i, L_JUNC] = (strut - junction_d) if on_lower else junction_d
        legs[i, L_JLOW] = 1.0 if on_lower else 0.0
        sec_a, sec_b = (_b2p(s) for s in pts.secondary_attachments)
        junction = _b2p(pts.junction)
        legs[i, L_SECA:L_SECA + 3] = sec_a
        legs[i, L_SECB:L_SECB + 3] = sec_b
        legs[i, L_SECL] = norm(junction - sec_a)
        legs[i, L_SECL + 1] = norm(junction - sec_b)
        legs[i, L_MU] = m_u
        legs[i, L_CU:L_CU + 3] = c_u
        legs[i, L_ML] = m_l
        legs[i, L_CL:L_CL + 3] = c_l
        legs[i, L_IU:L_IU + 9] = i_u.reshape(-1)
        legs[i, L_IL:L_IL + 9] = i_l.reshape(-1)
        foot_nominal[i] = _b2p(pts.footpad_joint)
    if before_finalize is not None:
        before_finalize(plant, legs)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    for i, (uj, pj) in enumerate(joints):
        index[i] = [uj.position_start(), uj.position_start() + 1, pj.position_start(),
                    uj.velocity_start(), uj.velocity_start() + 1, pj.velocity_start()]
    if not (platform.floating_positions_start() == 0 and platform.floating_velocities_start_in_v() == 0):
        raise RuntimeError("plant layout: the floating platform must come first in q and v")

    rings = []
    for frac in _BELLY_RINGS:
        ang = 2.0 * math.pi * np.arange(_BELLY_POINTS_PER_RING) / _BELLY_POINTS_PER_RING
        r = frac * spec.belly.radius
        rings.append(np.column_stack([r * np.cos(ang), r * np.sin(ang), np.full_like(ang, spec.belly.height)]))
    rings.append(np.array([[0.0, 0.0, spec.belly.height]]))
    return LanderModel(spec=spec, plant=plant, context=context, n_legs=n, nq=plant.num_positions(),
                       nv=plant.num_velocities(), legs=legs, index=index, platform_mass=m_p,
                       platform_com=com_p, platform_inertia=i_p, belly_points=np.vstack(rings),
                       foot_nominal=foot_nominal,
                       pad_radius=spec.leg.footpad.radius, pad_thickness=spec.leg.footpad.thickness,
                       lower_mass=lower_mass, total_mass=float(plant.CalcTotalMass(context)))
