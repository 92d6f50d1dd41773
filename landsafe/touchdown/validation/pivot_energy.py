"""Pivot-energy diagnostic: can the rotation a touchdown brings to its leading pads tip it over?

Thesis 3.4.1: a lander is dynamically stable when its rotational kinetic energy is insufficient
to lift the COM over the stability plane. At the instant the leading pads first touch, the
impulses they take act through the line of their pad joints, so the angular momentum L_e of the
whole lander about that line (unit vector e) is what the impact cannot change; a plastic pivot
about the line keeps E_rot = L_e^2 / (2 I_e) (I_e: the lander's inertia about the line). Tipping
needs the barrier E_b = m g (rho |z_perp| - r_perp . z): the potential energy to lift the COM
(at perpendicular offset r_perp, |r_perp| = rho, from the line) to its highest point over it.

``pivot_energy(spec, terrain, conditions, ...)`` runs the touchdown to the leading contact and
returns E_rot / E_b (signed: < 0 when the rotation turns the COM away from the line) with its
parts; > 1 means the rotation alone can carry the COM over the line. It replaces the former
``tipping_bound`` (a planar plastic-impact estimate, which is no upper bound on tipping: a plastic
first impact is the least spin-producing one). ``python -m landsafe.bench validation --pivot``
prints it per drop test and per lunar sample.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.multibody.tree import BodyIndex

from landsafe.lander.spec import LanderSpec
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.kernel import STEP_OK
from landsafe.touchdown.plant import build_model
from landsafe.touchdown.slots import LO_F_N, LO_PAD, OUT_LEG, OUT_PER_LEG
from landsafe.touchdown.simulate import TouchdownConditions, _resolve_gravity, _resolve_soil, _Run
from landsafe.touchdown.terrain import Terrain

LEADING_TOLERANCE = 0.01
"""m: pads within this of the most downhill pad at t = 0 are leading (a 2-2 pair, a 1-2-1 pad)."""


@dataclass(frozen=True)
class PivotEnergy:
    """The diagnostic at the leading contact (SI): ``ratio`` = sign * E_rot / E_b."""

    time: float                  # s since the start of the run
    edge: tuple[int, int]        # leg numbers (1-based) of the pad pair whose line is the pivot
    angular_momentum: float      # L_e [N m s], + towards tipping over the line
    spin: float                  # part of L_e that is rotation about the COM [N m s]
    inertia: float               # I_e [kg m2]
    rotational_energy: float     # E_rot [J]
    barrier: float               # E_b [J]
    ratio: float                 # sign(L_e) E_rot / E_b [1]


def _downhill(terrain: Terrain, cond: TouchdownConditions) -> np.ndarray:
    chi = terrain.downhill_azimuth if terrain.slope > 0.0 else cond.azimuth
    return np.array([math.cos(chi), math.sin(chi), 0.0])


def line_energy(plant, context, p_a: np.ndarray, p_b: np.ndarray, gravity: float,
                inside: np.ndarray) -> tuple[float, float, float, float, float]:
    """(L_e, spin, I_e, E_rot, E_b) of the plant's state about the line p_a -> p_b (world, m);
    ``inside``: a world point inside the support polygon (orients the outward side)."""
    e = (p_b - p_a) / np.linalg.norm(p_b - p_a)
    com = plant.CalcCenterOfMassPositionInWorld(context)
    mass = plant.CalcTotalMass(context)
    r = com - p_a
    r_perp = r - (r @ e) * e
    h_a = plant.CalcSpatialMomentumInWorldAboutPoint(context, p_a).rotational()
    h_c = plant.CalcSpatialMomentumInWorldAboutPoint(context, com).rotational()
    bodies = [BodyIndex(b) for b in range(1, plant.num_bodies())]  # all but the world
    m_w = plant.CalcSpatialInertia(context, plant.world_frame(), bodies)
    i_a = m_w.Shift(p_a).CalcRotationalInertia().CopyToFullMatrix3()
    i_e = float(e @ i_a @ e)
    # sign: + when the rotation moves the COM outwards over the line
    out = (p_a - inside) - ((p_a - inside) @ e) * e
    sign = 1.0 if np.cross(e, r_perp) @ out > 0.0 else -1.0
    l_e = sign * float(h_a @ e)
    spin = sign * float(h_c @ e)
    z = np.array([0.0, 0.0, 1.0])
    z_perp = z - (z @ e) * e
    barrier = mass * gravity * (np.linalg.norm(r_perp) * np.linalg.norm(z_perp) - r_perp @ z)
    return l_e, spin, i_e, l_e * l_e / (2.0 * i_e), float(barrier)


def pivot_energy(spec: LanderSpec, terrain: Terrain, conditions: TouchdownConditions, soil="R", gravity="L",
                 settings: TouchdownConfig | None = None, mu: float | None = None) -> PivotEnergy | None:
    """The pivot-energy diagnostic of one touchdown (module docstring); None if the leading pads
    never touch (or the run ends first)."""
    settings = settings or TouchdownConfig()
    g_code, g = _resolve_gravity(gravity)
    model = build_model(spec)
    run = _Run(model, terrain, conditions, _resolve_soil(soil, g_code), g, settings, mu)
    n = model.n_legs
    plant, context = model.plant, model.context
    down = _downhill(terrain, conditions)
    steps = int(math.ceil(settings.t_max / settings.dt))
    leading = None
    for k in range(steps):
        before = run.x.copy()  # the pads in ``out`` are those of the step's start
        code, _ = run.advance(1)
        legs = run.out[OUT_LEG:].reshape(n, OUT_PER_LEG)
        pads = legs[:, LO_PAD:LO_PAD + 3]
        if leading is None:
            along = pads @ down
            leading = np.flatnonzero(along > along.max() - LEADING_TOLERANCE)
        if code != STEP_OK:
            return None
        touched = leading[legs[leading, LO_F_N] > 0.0]
        if touched.size:
            # the state just before the leading impact: L_e is what that impact cannot change
            plant.SetPositionsAndVelocities(context, before)
            inside = pads.mean(axis=0)
            best = None
            for i in touched:  # edges through a touching leading pad; the most tip-prone one
                for j in ((i - 1) % n, (i + 1) % n):
                    parts = line_energy(plant, context, pads[i], pads[j], g, inside)
                    ratio = math.copysign(parts[3] / parts[4], parts[0])
                    if best is None or ratio > best.ratio:
                        edge = tuple(sorted((int(i) + 1, int(j) + 1)))
                        best = PivotEnergy(k * settings.dt, edge, parts[0], parts[1], parts[2], parts[3],
                                           parts[4], ratio)
            return best
    return None
