"""landsafe.touchdown: touchdown dynamics of a legged lander (thesis ch. 3-5).

Contract API (CONTRACT.md, interface 1)::

    from landsafe.touchdown import simulate_touchdown, TouchdownConditions, TouchdownResult, MEASURES, GRAVITY, SOILS

The Drake plant is built in ``plant``, the terrain height field in ``terrain``, the step loop in
``simulate``; the force laws are pure functions in ``honeycomb``, ``bending_rod``,
``footpad_contact``, ``bendix_soil``, ``strut_friction``, ``engine_thrust``.
"""

from landsafe.touchdown.simulate import MEASURES, TouchdownConditions, TouchdownResult, simulate_touchdown
from landsafe.touchdown.soils import GRAVITY, SOILS

__all__ = ["simulate_touchdown", "TouchdownConditions", "TouchdownResult", "MEASURES", "GRAVITY", "SOILS"]
