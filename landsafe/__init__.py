"""landsafe: probability of a safe touchdown of a legged planetary lander at a candidate site.

The package holds all logic of the workflow (the Snakemake rules only call it) and imports
neither Snakemake nor Drake at top level, so it can be used from a notebook.
"""

__version__ = "0.1.0"
