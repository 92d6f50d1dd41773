"""One touchdown on the engine the configuration names (``touchdown.engine``): ``simulate_touchdown``.

``simulate_touchdown(spec, terrain, initial, soil, gravity, settings, record, mu)`` -> TouchdownResult
hands the run to the compiled kernel (``simulate.simulate_touchdown_compiled``, ``engine: compiled``,
the default, docs/touchdown.md "The integrator") or to Drake's simulator
(``drake_engine.simulate_touchdown_drake``, ``engine: drake``, the cross-check, docs/touchdown.md
"The Drake engine"). The choice sits here, above both engines, because the Drake engine reuses the
compiled engine's run state, outcome rules and record (``simulate``): made in ``simulate``, it had
the two modules import each other.
"""

from __future__ import annotations

from landsafe.lander.spec import LanderSpec
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.simulate import TouchdownConditions, TouchdownResult, simulate_touchdown_compiled
from landsafe.touchdown.terrain import Terrain


def simulate_touchdown(spec: LanderSpec, terrain: Terrain, initial: TouchdownConditions, soil="R",
                       gravity="L", settings: TouchdownConfig | None = None, record: bool = False,
                       mu: float | None = None) -> TouchdownResult:
    """Simulate one touchdown (docs/touchdown.md "API"); never raises on a numerical failure.

    ``soil``: "R" rigid, "S" granular (lunar regolith under "L", quartz sand Wf34 under "E",
    ``soils.SOILS``) or a ``Soil``; ``gravity``: "L", "E" (``GRAVITY``) or m s-2; ``mu``
    overrides the spec's pad friction coefficient (``leg.footpad.friction_rigid`` / ``friction_soil``),
    e.g. for the oiled steel plate of drop test 4.
    Invalid arguments (unknown codes) raise ValueError before any simulation.
    """
    settings = settings or TouchdownConfig()
    if settings.engine == "drake":  # Drake's own simulator, the cross-check engine (drake_engine.py)
        from landsafe.touchdown.drake_engine import simulate_touchdown_drake
        return simulate_touchdown_drake(spec, terrain, initial, soil, gravity, settings, record, mu)
    return simulate_touchdown_compiled(spec, terrain, initial, soil, gravity, settings, record, mu)
