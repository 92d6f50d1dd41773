# Helpers shared by every rule file; included first.
#
# Every result path is written `results("<stage>/...")` (landsafe.paths, as PyPSA-Eur's
# `resources()`), the same helper the target lists of landsafe/*/targets.py use.

from landsafe.paths import results
from landsafe.terrain.targets import SITE_PATTERN


wildcard_constraints:
    site=SITE_PATTERN,


def lander_file(name):
    """The specification file of lander `name`, an input of every job that simulates it."""
    return config["landers"][name]
