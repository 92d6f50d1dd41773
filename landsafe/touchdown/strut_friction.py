"""Coulomb friction in the telescoping primary strut (thesis 3.3.2.4, eq. 3.8).

Signatures (stable; ``simulate`` calls them in the time-step loop)::

    fn = normal_force_on_axis(fx, fy, fz, ax, ay, az)       # |F_SS,n| [N]
    f = strut_friction_force(stroke_rate, fn, mu, v_reg)    # axial friction [N]

Eq. 3.8: F_friction = -mu_PS sgn(ds_p/dt) F_SS,n, with F_SS,n the component of the secondary
strut forces normal to the primary-strut axis (it presses the lower tube against the guide
bushings) and mu_PS = 0.35 (3.3.2.4). The sign function is regularised by the linear
saturation v / max(|v|, v_reg) (v_reg [m/s], default 1e-3): below v_reg the friction is
viscous with coefficient mu F_n / v_reg. A stuck strut therefore creeps under an axial load F
at v = v_reg F / (mu F_n); with v_reg = 1 mm/s this creep is < 1 mm/s, negligible against the
stroke rates of a touchdown (~1 m/s) and against the honeycomb, which takes the axial load
(the friction acts in parallel with it).

Sign convention: ``stroke_rate`` ds_p/dt [m/s], positive = strut shortening (compression
stroke, as in ``honeycomb``); the returned value is the generalised force on the stroke
coordinate, -mu F_n sat(v): negative while the strut shortens (it opposes the shortening),
i.e. it adds to the honeycomb's compressive force while stroking in and subtracts on rebound.
"""

from __future__ import annotations

import math

MU_PRIMARY_STRUT = 0.35
"""Friction factor in the primary-strut guide bushings [1] (3.3.2.4)."""
V_REG_DEFAULT = 1.0e-3
"""Default regularisation velocity of sgn() [m/s] (module docstring)."""


def normal_force_on_axis(fx: float, fy: float, fz: float, ax: float, ay: float, az: float) -> float:
    """Magnitude [N] of the part of force (fx, fy, fz) [N] normal to the unit axis (ax, ay, az).

    |F - (F . a) a| = sqrt(|F|^2 - (F . a)^2); the F_SS,n of eq. 3.8 when F is the resultant of
    the secondary-strut forces acting on the primary strut.
    """
    along = fx * ax + fy * ay + fz * az
    sq = fx * fx + fy * fy + fz * fz - along * along
    return math.sqrt(sq) if sq > 0.0 else 0.0


def strut_friction_force(stroke_rate: float, normal_force: float, mu: float = MU_PRIMARY_STRUT,
                         v_reg: float = V_REG_DEFAULT) -> float:
    """Friction on the stroke coordinate [N]: -mu F_SS,n sat(ds_p/dt / v_reg) (eq. 3.8).

    stroke_rate [m/s] (+ shortening), normal_force F_SS,n [N] >= 0, mu [1], v_reg [m/s] > 0.
    """
    scale = stroke_rate if stroke_rate > 0.0 else -stroke_rate
    if scale < v_reg:
        scale = v_reg
    return -mu * normal_force * stroke_rate / scale
