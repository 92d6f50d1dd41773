"""Primary-strut honeycomb load limiter (thesis 3.3.2.1, Table 3-2, Fig. 3-2; RLL: Table 8-2).

Signature (stable; ``simulate`` calls it in the time-step loop)::

    force, plastic = honeycomb_force(stroke, plastic, params)

* ``stroke``  -- primary-strut compression stroke s_p [m], positive = strut shorter than its
  deployed length (the lower tube has moved into the upper tube).
* ``plastic`` -- state: permanent crush (plastic stroke) accumulated so far [m], >= 0.
  Start a run with ``0.0``; feed the returned value into the next call.
* ``force``   -- axial compressive force the strut transmits [N], >= 0 (compression only:
  a honeycomb cartridge cannot pull, so a strut extended past its crushed length carries 0).

Model (Fig. 3-2): elastic with the combined-stage stiffness k_ps until the crush level
F_lim,j of the weakest intact stage j is reached, then perfectly plastic at F_lim,j until that
stage's crush stroke is used up; the next stage then engages (elastic ramp from F_lim,j to
F_lim,j+1 on the same k_ps). Unloading is an elastic rebound on k_ps. The quasi-static energy
of stage j is F_lim,j * stroke_j (Table 3-2: 285 / 530 / 840 J), the elastic part being
returned on unloading. After the last stage the crush budget is exhausted (strut bottomed
out): the law stays elastic on k_ps without further crush; the stroke measure flags this
against ``spec.limits.primary_stroke``.
"""

from __future__ import annotations

from typing import NamedTuple

from landsafe.numerics import left_sum


class HoneycombParams(NamedTuple):
    """Parameters of the staged honeycomb law, SI units."""

    k: float
    """Elastic stiffness of the combined stages k_ps [N/m] (LEM: 1.91e6, 3.3.2.1)."""
    f_lim: tuple[float, ...]
    """Crush (limit) force of each stage, in engagement order [N] (Table 3-2: 3.7/6.9/10.9 kN)."""
    stroke: tuple[float, ...]
    """Plastic crush stroke of each stage [m] (Table 3-2: 0.077 each)."""

    @property
    def total_stroke(self) -> float:
        """Crush budget of all stages [m]."""
        return left_sum(self.stroke)

    def stage_energy(self, j: int) -> float:
        """Quasi-static plastic energy of stage j, F_lim,j * stroke_j [J] (Table 3-2)."""
        return self.f_lim[j] * self.stroke[j]

    @classmethod
    def from_spec(cls, primary) -> "HoneycombParams":
        """From a ``LanderSpec.primary_absorber`` (duck-typed: ``stiffness``, ``stages``)."""
        return cls(float(primary.stiffness), tuple(float(s.limit_force) for s in primary.stages),
                   tuple(float(s.stroke) for s in primary.stages))


def honeycomb_force(stroke: float, plastic: float, p: HoneycombParams) -> tuple[float, float]:
    """Axial force of the staged honeycomb primary strut (eq.: Table 3-2 law, Fig. 3-2).

    Parameters
    ----------
    stroke : compression stroke s_p [m] (positive = shortening).
    plastic : permanent crush before this call [m] (state).
    p : :class:`HoneycombParams`.

    Returns
    -------
    (force [N] >= 0, permanent crush after this call [m]).
    """
    k = p.k
    elastic = stroke - plastic
    if elastic <= 0.0:
        return 0.0, plastic  # extended past the crushed length: no tension in a honeycomb
    trial = k * elastic
    # Find the stage that holds the current crush front (cumulative stage boundaries).
    boundary = 0.0
    f_lim = p.f_lim
    strokes = p.stroke
    n = len(f_lim)
    j = 0
    while j < n:
        boundary += strokes[j]
        if plastic < boundary:
            break
        j += 1
    if j == n:
        return trial, plastic  # all stages crushed: bottomed out, elastic end stop
    if trial <= f_lim[j]:
        return trial, plastic
    # Plastic flow: advance the crush front stage by stage until k*(s - plastic) <= F_lim.
    while True:
        candidate = stroke - f_lim[j] / k
        if candidate <= boundary:
            return f_lim[j], candidate
        plastic = boundary  # stage j fully crushed; stage j+1 takes the load elastically
        j += 1
        force = k * (stroke - plastic)
        if j == n or force <= f_lim[j]:
            return force, plastic
        boundary += strokes[j]
