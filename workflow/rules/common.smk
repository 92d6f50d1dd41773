# Helpers shared by every rule file; included first.
#
# A config section a job needs is a param `Section(CONFIG.<section>)`: the job gets the model
# validated once in the Snakefile, and Snakemake still compares the plain dict for reruns.
#
# Every result path is written `results("<stage>/...")` (landsafe.paths, as PyPSA-Eur's
# `resources()`), the same helper the target lists of landsafe/*/targets.py use.

from landsafe.paths import results
from landsafe.schema import Section
from landsafe.terrain.targets import SITE_PATTERN


wildcard_constraints:
    site=SITE_PATTERN,


def lander_file(name):
    """The specification file of lander `name`, an input of every job that simulates it."""
    return config["landers"][name]
