"""Body-frame points of every leg of a :class:`LanderSpec` (deployed, unstroked).

One place that turns the spec's in-plane leg description into 3-D points, used by
``mass_properties`` and by the plant builder, so the built plant and the analytic mass
properties cannot disagree on geometry. Frame and leg numbering: see ``landsafe.lander.spec``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from landsafe.lander.spec import LanderSpec
from landsafe.numerics import left_sum

Vec = tuple[float, float, float]


class LegPoints(NamedTuple):
    """Points of leg i in the body frame [m] and its primary-strut direction."""

    azimuth: float
    """theta_i [rad], from +y towards +z."""
    primary_attachment: Vec
    """Upper-tube joint on the platform."""
    footpad_joint: Vec
    """Pad joint (top-face centre of the pad)."""
    axis: Vec
    """Unit vector along the primary strut, from the attachment towards the pad."""
    junction: Vec
    """Where both secondary struts meet the primary strut."""
    secondary_attachments: tuple[Vec, Vec]
    """Platform ends of secondary struts a (+delta) and b (-delta)."""


def _in_plane(height: float, radial: float, azimuth: float) -> Vec:
    return (height, radial * math.cos(azimuth), radial * math.sin(azimuth))


def leg_azimuths(n_legs: int) -> list[float]:
    """theta_i = (i - 1) 2 pi / n [rad] for legs i = 1..n (leg 1 on +y, SPEC-INDEX)."""
    return [2.0 * math.pi * i / n_legs for i in range(n_legs)]


def leg_points(spec: LanderSpec) -> list[LegPoints]:
    """Geometry of legs 1..n in the body frame (deployed, unstroked)."""
    leg = spec.leg
    length = spec.strut_length
    out = []
    for theta in leg_azimuths(spec.n_legs):
        a = _in_plane(leg.primary_attachment.height, leg.primary_attachment.radial, theta)
        p = _in_plane(leg.footpad_joint.height, leg.footpad_joint.radial, theta)
        axis = tuple((p[k] - a[k]) / length for k in range(3))
        if spec.kinematics == "cantilever":
            junction = tuple(a[k] + leg.junction_distance * axis[k] for k in range(3))
        else:
            junction = tuple(p[k] - leg.junction_distance * axis[k] for k in range(3))
        delta = math.radians(leg.secondary_attachment.azimuth_offset_deg)
        sec = tuple(_in_plane(leg.secondary_attachment.height, leg.secondary_attachment.radial,
                              theta + sign * delta) for sign in (1.0, -1.0))
        out.append(LegPoints(theta, a, p, axis, junction, sec))
    return out


def distance(u: Vec, v: Vec) -> float:
    """Euclidean distance [m]."""
    return math.sqrt(left_sum((u[k] - v[k]) ** 2 for k in range(3)))


def secondary_strut_length(spec: LanderSpec) -> float:
    """Deployed length of a secondary strut member, attachment to junction [m]."""
    first = leg_points(spec)[0]
    return distance(first.secondary_attachments[0], first.junction)
