"""Analytic mass properties of a lander spec (thesis 3.3.1, Table 3-1, Annex A2, Table 5-1).

Every body is a Table 3-1 primitive (tube: hollow or solid cylinder; cuboid) with uniform
density; its inertia about its own centre is the textbook formula (the Annex A2 columns I_xx,
I_yy, I_zz are reproduced by them, see tests), shifted by Steiner's theorem. Leg tubes lie on
their member axis in the deployed, unstroked configuration (``geometry.leg_points``): the upper
tube from the primary attachment along the strut, the lower tube from the footpad joint up the
strut, each secondary strut body centred on its member, the pad disc horizontal below its joint.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from landsafe.lander.geometry import leg_points
from landsafe.lander.spec import LanderSpec
from landsafe.numerics import left_sum, norm, product


class MassProperties(NamedTuple):
    """Totals of the deployed, unstroked lander (SI, body frame: x vertical)."""

    mass: float
    """Total mass [kg]."""
    com: np.ndarray
    """Centre of mass (x, y, z) in the body frame [m]; x is x_COM above the baseplate."""
    inertia: np.ndarray
    """3x3 inertia tensor about the COM, body axes [kg m2]."""
    com_height: float
    """COM above flat ground, lander standing unstroked on its pads [m] (h_COM)."""
    ground_clearance: float
    """Belly envelope above flat ground [m] (x_gc, Table 4-1)."""
    footprint_diameter: float
    """Pad-centre circle diameter [m] (d_FP, Table 4-1)."""


def tube_inertia(mass: float, outer_radius: float, inner_radius: float, length: float) -> tuple[float, float]:
    """(axial, transverse) inertia of a uniform hollow cylinder about its centre [kg m2]."""
    r2 = outer_radius ** 2 + inner_radius ** 2
    return mass * r2 / 2.0, mass * (3.0 * r2 + length ** 2) / 12.0


def cuboid_inertia(mass: float, lx: float, ly: float, lz: float) -> np.ndarray:
    """Diagonal inertia of a uniform cuboid with edges lx, ly, lz about its centre [kg m2]."""
    return mass / 12.0 * np.diag([ly ** 2 + lz ** 2, lx ** 2 + lz ** 2, lx ** 2 + ly ** 2])


def _along(axial: float, transverse: float, axis) -> np.ndarray:
    u = np.asarray(axis, dtype=float)
    u = u / norm(u)
    return transverse * np.eye(3) + (axial - transverse) * np.outer(u, u)


def body_list(spec: LanderSpec) -> list[tuple[str, float, np.ndarray, np.ndarray]]:
    """Every body as (name, mass [kg], centre [m], inertia about its centre [kg m2], body axes)."""
    bodies = []
    for b in spec.platform:
        if b.shape == "tube":
            ax, tr = tube_inertia(b.mass, b.outer_radius, b.inner_radius, b.length)
            inertia = _along(ax, tr, (1.0, 0.0, 0.0))
        else:
            inertia = cuboid_inertia(b.mass, b.length, b.width, b.height)
        for k, pos in enumerate(b.positions):
            bodies.append((f"{b.name}_{k + 1}" if len(b.positions) > 1 else b.name, b.mass,
                           np.asarray(pos, dtype=float), inertia))
    leg = spec.leg
    for i, pts in enumerate(leg_points(spec), start=1):
        a = np.asarray(pts.primary_attachment)
        p = np.asarray(pts.footpad_joint)
        u = np.asarray(pts.axis)
        for name, tube, centre in (
                ("upper_tube", leg.upper_tube, a + u * leg.upper_tube.length / 2.0),
                ("lower_tube", leg.lower_tube, p - u * leg.lower_tube.length / 2.0)):
            ax, tr = tube_inertia(tube.mass, tube.outer_radius, tube.inner_radius, tube.length)
            bodies.append((f"leg{i}_{name}", tube.mass, centre, _along(ax, tr, u)))
        j = np.asarray(pts.junction)
        t = leg.secondary_tube
        ax, tr = tube_inertia(t.mass, t.outer_radius, t.inner_radius, t.length)
        for tag, s in zip("ab", pts.secondary_attachments):
            s = np.asarray(s)
            bodies.append((f"leg{i}_secondary_{tag}", t.mass, (s + j) / 2.0, _along(ax, tr, j - s)))
        pad = leg.footpad
        ax, tr = tube_inertia(pad.mass, pad.radius, 0.0, pad.thickness)
        bodies.append((f"leg{i}_footpad", pad.mass, p - np.array([pad.thickness / 2.0, 0.0, 0.0]),
                       _along(ax, tr, (1.0, 0.0, 0.0))))
    return bodies


def mass_properties(spec: LanderSpec) -> MassProperties:
    """Mass, COM, inertia about the COM, h_COM, ground clearance and footprint of ``spec``."""
    bodies = body_list(spec)
    mass = left_sum(m for _, m, _, _ in bodies)
    com = left_sum(m * c for _, m, c, _ in bodies) / mass
    inertia = np.zeros((3, 3))
    for _, m, c, i_c in bodies:
        d = c - com
        inertia += i_c + m * (product(d, d) * np.eye(3) - np.outer(d, d))
    return MassProperties(mass, com, inertia, float(com[0] - spec.ground_height),
                          spec.ground_clearance, spec.footprint_diameter)
