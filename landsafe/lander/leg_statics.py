"""Statics of one leg: how much of a pad load the secondary struts carry (3.3.2.1-3.3.2.2).

The leg (upper and lower primary-strut tube) hangs on a universal joint at the primary
attachment, free in the two rotations normal to the strut, and is held in those by the two
secondary struts, two-force members from the platform to the junction. A pad force F then
splits into secondary-strut forces t_a, t_b (+ = tension) fixed by the moment balance about
the two joint axes,

    [(p - h) x F + sum_j (J - h) x t_j u_j] . b_k = 0,   k = 1, 2,

with h the attachment, p the pad joint, J the junction, u_j the unit vector from J to the
strut's platform end and b_1, b_2 normal to the strut, and the primary strut's axial load (the
honeycomb): the pad force's component towards the attachment (cantilever), plus that of the
secondary forces when they act on the lower tube (inverted tripod). For the design check of a landing gear
the interesting case is a vertical pad force that just crushes the primary strut (its first
stage limit): if the secondary struts then exceed their tension yield, they stretch plastically
on every firm landing whose pad is not held by friction (docs/lander.md, RLL).

The design rule (SPEC-INDEX, "RLL leg geometry"): that ratio is at most
:data:`MAX_YIELD_RATIO` = 0.9 (LEM-4C: 0.86). ``load_lander_spec`` warns, naming the ratio, when a
spec breaks it (:func:`check_load_limiter_rule`).

``python -m landsafe.lander.leg_statics config/landers/*.yaml`` prints the check.
"""

from __future__ import annotations

import math
import sys
import warnings
from typing import NamedTuple

import numpy as np

from landsafe.lander.geometry import leg_points
from landsafe.lander.spec import LanderSpec, read_lander_spec


MAX_YIELD_RATIO = 0.9
"""Load-limiter design rule: secondary tension at primary crush onset / its yield (SPEC-INDEX)."""


class LoadLimiterWarning(UserWarning):
    """A lander spec whose secondary struts yield in tension before its primary strut crushes."""


class LegStatics(NamedTuple):
    """Load split of leg 1 under a vertical pad force (SI)."""

    strut_tilt: float
    """Angle of the primary strut from the vertical [rad]."""
    axial_per_vertical: float
    """Primary-strut compression per unit vertical pad force [1]."""
    secondary_per_vertical: tuple[float, float]
    """Secondary-strut forces (a, b; + = tension) per unit vertical pad force [1]."""
    secondary_at_crush: float
    """Larger secondary tension when the primary strut reaches its first crush limit [N]."""
    tension_yield: float
    """Secondary tension at the onset of plastic stroke, tension_a + tension_c (Table 3-3 / 8-2) [N]."""

    @property
    def yield_ratio(self) -> float:
        """secondary_at_crush / tension_yield [1]: > 1 means the secondaries yield before the primary crushes."""
        return self.secondary_at_crush / self.tension_yield


def secondary_forces(spec: LanderSpec, pad_force) -> tuple[float, float, float]:
    """(t_a, t_b, primary compression) [N] of leg 1 for a pad force [N] in the body frame (x up)."""
    leg = leg_points(spec)[0]
    h = np.array(leg.primary_attachment)
    p = np.array(leg.footpad_joint)
    junction = np.array(leg.junction)
    axis = np.array(leg.axis)
    f = np.asarray(pad_force, dtype=float)
    b1 = np.cross(axis, [1.0, 0.0, 0.0] if abs(axis[0]) < 0.9 else [0.0, 1.0, 0.0])
    b1 /= np.linalg.norm(b1)
    b2 = np.cross(axis, b1)
    cols = []
    for attachment in leg.secondary_attachments:
        u = np.array(attachment) - junction
        cols.append(np.cross(junction - h, u / np.linalg.norm(u)))
    moment = np.cross(p - h, f)
    a_mat = np.array([[c @ b for c in cols] for b in (b1, b2)])
    t = np.linalg.solve(a_mat, -np.array([moment @ b1, moment @ b2]))
    on_lower_tube = f.copy()
    if spec.kinematics == "inverted_tripod":
        for t_j, attachment in zip(t, leg.secondary_attachments):
            u = np.array(attachment) - junction
            on_lower_tube += t_j * u / np.linalg.norm(u)
    return float(t[0]), float(t[1]), float(-(on_lower_tube @ axis))


def leg_statics(spec: LanderSpec) -> LegStatics:
    """The design check of the module docstring for leg 1 of ``spec``."""
    vertical = np.array([1.0, 0.0, 0.0])
    t_a, t_b, axial = secondary_forces(spec, vertical)
    tilt = math.acos(min(1.0, abs(float(np.array(leg_points(spec)[0].axis) @ vertical))))
    crush = spec.primary_absorber.stages[0].limit_force
    sec = spec.secondary_absorber
    return LegStatics(tilt, axial, (t_a, t_b), max(t_a, t_b) * crush / axial, sec.tension_a + sec.tension_c)


def check_load_limiter_rule(spec: LanderSpec, source: str = "lander spec") -> float:
    """Warn (:class:`LoadLimiterWarning`) when ``spec`` breaks the design rule; return the ratio."""
    ratio = leg_statics(spec).yield_ratio
    if ratio > MAX_YIELD_RATIO:
        warnings.warn(f"{source}: {spec.name} breaks the load-limiter design rule: at primary crush onset "
                      f"(vertical pad load) the secondary tension is {ratio:.2f} x its yield (rule: <= "
                      f"{MAX_YIELD_RATIO}); its secondary struts will stretch plastically on firm landings "
                      f"(python -m landsafe.lander.leg_statics {source})", LoadLimiterWarning, stacklevel=3)
    return ratio


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    for path in argv:
        spec = read_lander_spec(path)     # the rule is printed below, not warned about
        s = leg_statics(spec)
        print(f"{spec.name:8s} strut tilt {math.degrees(s.strut_tilt):5.1f} deg; per unit vertical pad force: "
              f"primary {s.axial_per_vertical:.3f}, secondary {s.secondary_per_vertical[0]:.3f} / "
              f"{s.secondary_per_vertical[1]:.3f}; at primary crush onset the secondary tension is "
              f"{s.secondary_at_crush:.0f} N = {s.yield_ratio:.2f} x its yield {s.tension_yield:.0f} N"
              f" ({'meets' if s.yield_ratio <= MAX_YIELD_RATIO else 'BREAKS'} the <= {MAX_YIELD_RATIO} rule)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
