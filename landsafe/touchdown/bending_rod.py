"""Secondary-strut bending-rod load limiter (thesis 3.3.2.2, Table 3-3, Fig. 3-3; RLL: Table 8-2).

Signature (stable; ``simulate`` calls it in the time-step loop)::

    force, state = bending_rod_force(extension, state, params)

* ``extension`` -- secondary-strut length change s [m] from its deployed length,
  positive = tension (strut longer), negative = compression (strut shorter).
* ``state``     -- :class:`BendingRodState` (start a run with ``BENDING_ROD_VIRGIN``).
* ``force``     -- axial force [N], positive = tension (the strut pulls its end points
  together), negative = compression (pushes them apart).

Model. Elastic on k_ss, then plastic with the hardening laws of Table 3-3 (SPEC-INDEX reading:
F in kN, s in m, "k_ss = 350 N/m" read as 350 kN/m)::

    tension      F_t(p_t) = 0.92 exp(42.0 p_t) + 2     [kN]   (RLL: exp(35 p_t) + 2.5)
    compression  F_c(p_c) = 2.8 exp(-0.61 p_c)         [kN]   (RLL: 3.5 exp(-0.6 p_c))

The argument of each law is the *plastic* stroke accumulated in that direction (p_t, p_c >= 0,
magnitudes). This reading makes the quasi-static energies of Table 3-3 come out: loading to the
tabulated maximum (total) stroke, elastic part included, absorbs 88 J in tension (table ~85 J)
and 181 J in compression (table ~180 J); reading the laws as functions of the total stroke
would give 115 J in tension. The compression law is applied with p_c as a magnitude, as the
SPEC-INDEX does (its 190 J check integrates exp(-0.61 s) over s in [0, 0.07]); with a signed
argument the force at 70 mm would differ by 4 %, energy by 3 %.
Unloading from either plastic branch is an elastic rebound on k_ss (3.3.2.2: "assumes a full
elastic rebound"); the permanent set ``offset`` = p_t - p_c. The tabulated maximum strokes
(Table 3-3: 30 mm tension, 70 mm compression) are functional limits checked by the measures
(``spec.limits``); the law itself continues on its hardening curve beyond them.
"""

from __future__ import annotations

import math
from typing import NamedTuple


class BendingRodParams(NamedTuple):
    """Parameters of the bending-rod law, SI units (N, m)."""

    k: float
    """Elastic stiffness k_ss [N/m] (LEM: 350e3, SPEC-INDEX reading of "350 N/m")."""
    tension_a: float
    """Tension law F_t = a exp(b p) + c: a [N] (LEM 920)."""
    tension_b: float
    """Tension exponent b [1/m] (LEM 42.0)."""
    tension_c: float
    """Tension offset c [N] (LEM 2000)."""
    compression_a: float
    """Compression law F_c = a exp(b p) (magnitude): a [N] (LEM 2800)."""
    compression_b: float
    """Compression exponent b [1/m] (LEM -0.61)."""

    def yield_tension(self, p_t: float) -> float:
        """Tension yield force F_t(p_t) [N] after plastic tension stroke p_t [m] (Table 3-3)."""
        return self.tension_a * math.exp(self.tension_b * p_t) + self.tension_c

    def yield_compression(self, p_c: float) -> float:
        """Compression yield force magnitude F_c(p_c) [N] after plastic stroke p_c [m] (Table 3-3)."""
        return self.compression_a * math.exp(self.compression_b * p_c)

    @classmethod
    def from_spec(cls, secondary) -> "BendingRodParams":
        """From a ``LanderSpec.secondary_absorber`` (duck-typed field names)."""
        return cls(float(secondary.stiffness), float(secondary.tension_a), float(secondary.tension_b),
                   float(secondary.tension_c), float(secondary.compression_a),
                   float(secondary.compression_b))


class BendingRodState(NamedTuple):
    """History of one bending rod [m]: plastic strokes in tension and compression (>= 0)."""

    plastic_tension: float
    plastic_compression: float


BENDING_ROD_VIRGIN = BendingRodState(0.0, 0.0)
"""State of an undeformed rod."""

_NEWTON_TOL = 1e-6  # N; the hardening slopes are << k, two iterations reach it


def bending_rod_force(extension: float, state: BendingRodState,
                      p: BendingRodParams) -> tuple[float, BendingRodState]:
    """Axial force of an elastic-plastic bending rod (Table 3-3 / Table 8-2 law, see module doc).

    Parameters
    ----------
    extension : strut length change s [m], + tension / - compression.
    state : plastic strokes before this call.
    p : :class:`BendingRodParams`.

    Returns
    -------
    (force [N], + tension / - compression; state after this call).
    """
    p_t, p_c = state
    k = p.k
    force = k * (extension - p_t + p_c)
    if force > 0.0:
        f_y = p.tension_a * math.exp(p.tension_b * p_t) + p.tension_c
        if force <= f_y:
            return force, state
        # Return mapping: find dp >= 0 with k*(s - (p_t + dp) + p_c) = F_t(p_t + dp) (Newton).
        dp = 0.0
        for _ in range(20):
            e = p.tension_a * math.exp(p.tension_b * (p_t + dp))
            residual = force - k * dp - (e + p.tension_c)
            if -_NEWTON_TOL < residual < _NEWTON_TOL:
                break
            dp += residual / (k + p.tension_b * e)
        p_t += dp
        return k * (extension - p_t + p_c), BendingRodState(p_t, p_c)
    if force < 0.0:
        f_y = p.compression_a * math.exp(p.compression_b * p_c)
        if -force <= f_y:
            return force, state
        dp = 0.0
        for _ in range(20):
            e = p.compression_a * math.exp(p.compression_b * (p_c + dp))
            residual = -force - k * dp - e
            if -_NEWTON_TOL < residual < _NEWTON_TOL:
                break
            dp += residual / (k + p.compression_b * e)
        p_c += dp
        return k * (extension - p_t + p_c), BendingRodState(p_t, p_c)
    return 0.0, state
