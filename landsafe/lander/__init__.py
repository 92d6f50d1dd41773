"""Lander specifications and their analytic mass properties (thesis 3.2-3.3.1, Annex A2).

API (stable)::

    from landsafe.lander import LanderSpec, load_lander_spec, mass_properties, leg_points
    spec = load_lander_spec("config/landers/lem4c.yaml")
    mp = mass_properties(spec)       # mass, com, inertia (about COM), com_height, ground_clearance, footprint_diameter
    legs = leg_points(spec)          # body-frame points of every leg (deployed, unstroked)
    leg_statics(spec).yield_ratio    # secondary tension at primary crush / its yield (leg_statics)
"""

from landsafe.lander.geometry import LegPoints, leg_points, secondary_strut_length
from landsafe.lander.leg_statics import LegStatics, leg_statics
from landsafe.lander.mass_properties import MassProperties, body_list, mass_properties
from landsafe.lander.spec import LanderSpec, read_lander_spec
from landsafe.lander.spec_file import load_lander_spec

__all__ = ["LanderSpec", "LegPoints", "LegStatics", "MassProperties", "body_list", "leg_points", "leg_statics",
           "load_lander_spec", "mass_properties", "read_lander_spec", "secondary_strut_length"]
