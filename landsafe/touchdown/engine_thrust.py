"""Main-engine thrust with MECO delay and exponential decay (thesis 3.3.2.5, eq. 3.9, Fig. 3-9).

Signature (stable; ``kernel`` calls it in the time-step loop)::

    f = engine_thrust(t, t_contact, params)   # thrust magnitude along body +x [N]

``t`` [s] simulation time; ``t_contact`` [s] time of first ground contact t_0 (sensed by
contact switches), ``math.inf`` (or NaN) while no pad has touched. Eq. 3.9:

    F(t) = F_THRUST                                  t <= t_MECO = t_0 + t_DELAY
    F(t) = F_THRUST exp(-(t - t_MECO) / T_D)         t >  t_MECO

Before touchdown the thrust offsets the vehicle's weight W (3.3.2.5), so F_THRUST defaults to
the weight: ``EngineParams.hovering(mass, gravity, ...)``. Off by default in the lander specs
(the validation drop tests of chapter 4/5 are unpropelled); disabled params give 0 N.
"""

from __future__ import annotations

import math
from typing import NamedTuple


class EngineParams(NamedTuple):
    """Thrust profile of eq. 3.9 (SI)."""

    enabled: bool
    """False -> no thrust (default of every spec)."""
    thrust: float
    """F_THRUST before MECO [N]."""
    delay: float
    """t_DELAY = t_MECO - t_0 [s]."""
    decay_time: float
    """Decay time constant T_D [s] (> 0)."""

    @classmethod
    def hovering(cls, mass: float, gravity: float, delay: float, decay_time: float,
                 enabled: bool = True) -> "EngineParams":
        """Thrust = weight m g [N] (3.3.2.5: "prior to touchdown the thrust offsets the weight")."""
        return cls(enabled, mass * gravity, delay, decay_time)

    @classmethod
    def from_spec(cls, engine, mass: float, gravity: float) -> "EngineParams":
        """From a ``LanderSpec.engine`` (duck-typed); ``thrust: null`` -> weight ``mass`` x ``gravity``."""
        thrust = mass * gravity if engine.thrust is None else float(engine.thrust)
        return cls(bool(engine.enabled), thrust, float(engine.meco_delay), float(engine.decay_time))


ENGINE_OFF = EngineParams(False, 0.0, 0.0, 1.0)


def engine_thrust(t: float, t_contact: float, p: EngineParams) -> float:
    """Thrust magnitude [N] along body +x at time ``t`` [s] (eq. 3.9); see module docstring."""
    if not p.enabled:
        return 0.0
    if not t_contact <= t:  # no contact yet (inf or NaN) or before it
        return p.thrust
    after = t - t_contact - p.delay
    if after <= 0.0:
        return p.thrust
    return p.thrust * math.exp(-after / p.decay_time)
