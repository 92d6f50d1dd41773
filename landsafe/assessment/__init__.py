"""Failure maps and the landing-safety assessment (thesis 8.2, 8.4, eq. 1.3, 8.1-8.7).

Equations on their own: :func:`instability_probability` (eq. 8.1 at S_ub of eq. 8.2, and the
Weibull variant), :func:`stroke_exceedance_probability` (eq. 8.3), :func:`contact_probability`
(eq. 8.4-8.7). Maps: :mod:`landsafe.assessment.failure_maps`; eq. 1.3 on the dispersion grid:
:mod:`landsafe.assessment.safety`; the rule-level file steps: :mod:`landsafe.assessment.run`; the rules'
entry points: :mod:`landsafe.assessment.stage`.
docs/assessment.md describes the readings made.
"""

from landsafe.assessment.contact import contact_probability
from landsafe.assessment.failure_maps import MODES, TerrainLayers, classify, composite_map, failure_map, failure_maps
from landsafe.assessment.instability import (
    instability_probability,
    slope_confidence_bounds,
    weibull_instability_probability,
)
from landsafe.assessment.safety import aggregate_to_cells, landing_safety
from landsafe.assessment.stroke import stroke_exceedance_probability

__all__ = [
    "MODES",
    "TerrainLayers",
    "aggregate_to_cells",
    "classify",
    "composite_map",
    "contact_probability",
    "failure_map",
    "failure_maps",
    "instability_probability",
    "landing_safety",
    "slope_confidence_bounds",
    "stroke_exceedance_probability",
    "weibull_instability_probability",
]
