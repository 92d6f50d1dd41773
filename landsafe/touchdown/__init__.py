"""landsafe.touchdown: touchdown dynamics of a legged lander (thesis ch. 3-5).

Contract API::

    from landsafe.touchdown import simulate_touchdown, TouchdownConditions, TouchdownResult, MEASURES, GRAVITY, SOILS

The Drake plant is built in ``plant``, the terrain height field in ``terrain``; ``engines`` picks the
engine of ``simulate_touchdown``: the compiled step (``kernel``) with its driver (``simulate``), or
Drake's simulator (``drake_engine``); the force laws are pure functions in ``honeycomb``, ``bending_rod``,
``footpad_contact``, ``bendix_soil``, ``strut_friction``, ``engine_thrust``.

The names are resolved on first use (PEP 562), so that reading the configuration
(``landsafe.touchdown.config``) does not import Drake and numba.
"""

from importlib import import_module

_EXPORTS = {
    "simulate_touchdown": "landsafe.touchdown.engines",
    "TouchdownConditions": "landsafe.touchdown.simulate",
    "TouchdownResult": "landsafe.touchdown.simulate",
    "MEASURES": "landsafe.touchdown.simulate",
    "GRAVITY": "landsafe.touchdown.soils",
    "SOILS": "landsafe.touchdown.soils",
}

__all__ = list(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'landsafe.touchdown' has no attribute {name!r}")
