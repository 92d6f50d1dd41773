"""Footpad contact on a hard (rigid, rocky) surface: thesis 3.3.2.3, eq. 3.2 and 3.3.

Signatures (stable; ``simulate`` calls them in the time-step loop)::

    fn = rigid_normal_force(depth, depth_rate, k, c)                       # eq. 3.2 (+ damping)
    ft1, ft2 = coulomb_friction(v1, v2, fn, mu, v_reg)                     # eq. 3.3, regularised
    ft1, ft2, anchor = stick_slip_friction(u1, u2, v1, v2, fn, anchor, mu, k_t, c_t)

Sign conventions: ``depth`` [m] is the penetration of the pad sole below the terrain surface
along the surface normal (> 0 in contact), ``depth_rate`` [m/s] its time derivative (> 0 when
penetrating). ``fn`` [N] >= 0 pushes the pad out along the normal. Tangential quantities are
components in any orthonormal pair of surface-tangent directions (t1, t2) chosen by the caller;
the returned friction components are in the same pair and oppose the slip.

Normal law. Eq. 3.2 gives a Hertzian spring k_R = 2 r_pad E_pad / (1 - nu_pad^2) (about
2.4e10 N/m for the LEM's aluminium pad, r = 0.15 m), far stiffer than the strut elastics in
series with it (k_ps = 1.91e6 N/m). SPEC-INDEX allows a penalty stiffness of at least 10 x the
stiffest element in series (``penalty_stiffness``); the stiffness and a linear damping c are
parameters. The damped force is clipped at 0 (no adhesion), so the contact cannot pull.

Friction. Eq. 3.3, F_t = -mu sgn(v_h) F_n, has a discontinuous sign function. Two forms:

* ``coulomb_friction``: sgn replaced by the linear saturation v / max(|v|, v_reg). Below
  ``v_reg`` the force is viscous, so a pad loaded tangentially by less than mu F_n *creeps* at
  |v| = v_reg * F_t / (mu F_n) instead of sticking: on a 15 deg slope with mu = 0.5 a pad creeps
  at ~0.54 v_reg. Fine for sliding phases; not a true stiction model.
* ``stick_slip_friction`` (default recommendation for slopes): an elastic-plastic tangential
  "anchor" spring. The anchor is the surface point the pad sticks to (state, 2 floats, tangent
  coordinates u1, u2 of the pad in the same fixed surface frame). While the spring force
  k_t |u - anchor| + c_t |v| stays below mu F_n the pad sticks with no creep (the force balances
  any tangential load up to mu F_n, i.e. slopes up to arctan mu); above it the anchor is dragged
  so that the force equals mu F_n opposite to the slip velocity (Coulomb sliding, eq. 3.3).
"""

from __future__ import annotations

import math


def hertz_stiffness(pad_radius: float, youngs_modulus: float, poisson_ratio: float) -> float:
    """k_R = 2 r_pad E_pad / (1 - nu_pad^2) [N/m], eq. 3.2 (r [m], E [Pa], nu [1])."""
    return 2.0 * pad_radius * youngs_modulus / (1.0 - poisson_ratio * poisson_ratio)


def penalty_stiffness(stiffest_series_element: float, factor: float = 10.0) -> float:
    """Penalty contact stiffness [N/m] = factor x the stiffest element in series (SPEC-INDEX 3.2)."""
    return factor * stiffest_series_element


def critical_damping(stiffness: float, mass: float, ratio: float = 1.0) -> float:
    """Linear damping c = 2 ratio sqrt(k m) [N s/m] of a contact carrying ``mass`` [kg]."""
    return 2.0 * ratio * math.sqrt(stiffness * mass)


def rigid_normal_force(depth: float, depth_rate: float, k: float, c: float) -> float:
    """Normal force on a rigid surface [N]: max(0, k s_n + c ds_n/dt) for s_n > 0 (eq. 3.2).

    depth [m], depth_rate [m/s], k [N/m] (eq. 3.2 or a penalty value), c [N s/m].
    """
    if depth <= 0.0:
        return 0.0
    f = k * depth + c * depth_rate
    return f if f > 0.0 else 0.0


def coulomb_friction(v1: float, v2: float, fn: float, mu: float,
                     v_reg: float) -> tuple[float, float]:
    """Regularised Coulomb friction (eq. 3.3) [N, N]: -mu F_n v / max(|v|, v_reg).

    v1, v2 : slip velocity components in the tangent plane [m/s]; fn [N] >= 0; mu [1];
    v_reg : regularisation velocity [m/s] (> 0), below which the force is proportional to v.
    """
    speed = math.sqrt(v1 * v1 + v2 * v2)
    scale = -mu * fn / (speed if speed > v_reg else v_reg)
    return scale * v1, scale * v2


def stick_slip_friction(u1: float, u2: float, v1: float, v2: float, fn: float,
                        anchor: tuple[float, float], mu: float, k_t: float,
                        c_t: float) -> tuple[float, float, tuple[float, float]]:
    """Coulomb friction with true stiction (eq. 3.3 when sliding), see module docstring.

    u1, u2 : pad position in fixed surface-tangent coordinates [m];
    v1, v2 : pad slip velocity in the same coordinates [m/s];
    fn : normal force [N] (0 -> no contact, the anchor is reset to the pad position);
    anchor : (a1, a2) stick point [m] (state; start with the pad position at first contact);
    mu [1]; k_t : tangential stick stiffness [N/m]; c_t : tangential damping [N s/m].

    Returns (f1, f2, new anchor) with |f| <= mu fn.
    """
    if fn <= 0.0:
        return 0.0, 0.0, (u1, u2)
    a1, a2 = anchor
    f1 = -k_t * (u1 - a1) - c_t * v1
    f2 = -k_t * (u2 - a2) - c_t * v2
    f_max = mu * fn
    mag = math.sqrt(f1 * f1 + f2 * f2)
    if mag <= f_max:
        return f1, f2, anchor
    # Sliding: force of magnitude mu F_n along the trial direction; move the anchor so that the
    # spring alone carries it (the damper part is dropped while sliding, as in Coulomb's law).
    scale = f_max / mag
    f1 *= scale
    f2 *= scale
    return f1, f2, (u1 + f1 / k_t, u2 + f2 / k_t)
