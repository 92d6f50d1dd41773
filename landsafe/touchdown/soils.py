"""Reference soils (thesis Annex A3), surface codes and gravity levels of the analysis cases.

``SOILS`` maps the surface code of an analysis-case name (thesis 6.4, Table 6-7; 8.2) to the
contact model: ``"R"`` rigid (hard surface, eq. 3.2-3.3) -> ``None``; ``"S"`` soft granular soil
(eq. 3.4-3.7) -> a mapping gravity code -> :class:`Soil`. Every soil case of the thesis is lunar
(``F-S-L`` in Table 6-7, ``S00-F-S-L`` in 8.2 "assuming Lunar Regolith with parameters given in
annex A3"), so ``SOILS["S"]["L"]`` is lunar regolith. The quartz sand Wf34 is the soil of the
Earth-gravity footpad drop test of 3.3.2.3 (Schroeder et al. 2011), so ``SOILS["S"]["E"]`` is
Wf34. Use :func:`soil_for` rather than indexing by hand.

``GRAVITY`` [m s-2]: "L" = 1.62 (thesis Table 6-7, lunar gravity of all campaigns),
"E" = 9.81 (standard gravity as used by the thesis, Annex A3 n_g = g / 9.81; drop tests of 4.3).

Soil stiffness for the elastic branches (Table 3-4 branches 2 and 4): the thesis computes k_s
by eq. 3.2 "using an elastic modulus E_s and Poisson's number nu_s describing a granular soil
under a confining pressure" but gives no values. Reading: E_s = 20 MPa, nu_s = 0.3 for both
soils (the middle of the range for medium-dense sand in soil-mechanics texts, 10-50 MPa;
k_s = 6.6e6 N/m for a 150 mm pad, i.e. ~100 x k_ms as the thesis requires, k_s >> k_ms).
"""

from __future__ import annotations

import math
from typing import NamedTuple


class Soil(NamedTuple):
    """Soil-mechanical descriptors of Annex A3 (SI)."""

    name: str
    friction_angle: float
    """Internal friction angle Phi [rad]."""
    cohesion: float
    """Cohesion C [Pa]."""
    density: float
    """Bulk density rho [kg m-3]."""
    relative_density_surface: float
    """Relative density D_r at the surface [1]."""
    relative_density_deep: float
    """Relative density D_r at ``reference_depth`` and below [1]."""
    reference_depth: float
    """Depth at which D_r reaches ``relative_density_deep`` [m] (linear in between)."""
    youngs_modulus: float
    """Confined elastic modulus E_s for k_s (eq. 3.2) [Pa]; reading, see module docstring."""
    poisson_ratio: float
    """Poisson ratio nu_s for k_s (eq. 3.2) [1]; reading, see module docstring."""
    source: str


QUARTZ_SAND_WF34 = Soil(
    name="quartz sand Wf34", friction_angle=math.radians(32.0), cohesion=60.0, density=1400.0,
    relative_density_surface=0.22, relative_density_deep=0.70, reference_depth=0.40,
    youngs_modulus=20.0e6, poisson_ratio=0.3,
    source="thesis Annex A3 (Schroeder et al. 2011); E_s, nu_s: reading (module docstring)")

LUNAR_REGOLITH = Soil(
    name="lunar regolith", friction_angle=math.radians(42.0), cohesion=500.0, density=1500.0,
    relative_density_surface=0.30, relative_density_deep=0.75, reference_depth=0.25,
    youngs_modulus=20.0e6, poisson_ratio=0.3,
    source="thesis Annex A3 (Carrier et al. 1991); E_s, nu_s: reading (module docstring)")

GRAVITY: dict[str, float] = {"L": 1.62, "E": 9.81}
"""Gravity by case code [m s-2]: L = Moon (Table 6-7: 1.62), E = Earth (9.81, Annex A3 n_g)."""

SOILS: dict[str, dict[str, Soil] | None] = {
    "R": None,
    "S": {"L": LUNAR_REGOLITH, "E": QUARTZ_SAND_WF34},
}
"""Surface code -> contact model: "R" rigid (None), "S" granular soil by gravity code."""


def soil_for(surface: str, gravity: str) -> Soil | None:
    """The soil of surface code ``surface`` ("R"/"S") under gravity code ``gravity`` ("L"/"E").

    Returns None for the rigid surface. Raises ValueError naming the bad code.
    """
    if gravity not in GRAVITY:
        raise ValueError(f"unknown gravity code {gravity!r}; expected one of {sorted(GRAVITY)}")
    if surface not in SOILS:
        raise ValueError(f"unknown surface code {surface!r}; expected one of {sorted(SOILS)}")
    by_gravity = SOILS[surface]
    return None if by_gravity is None else by_gravity[gravity]
