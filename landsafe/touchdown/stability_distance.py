"""Stability distance d_stab (thesis 3.4.1, eq. 3.10, eq. 6.12; Zupp 1971).

d_stab,i = d_ci . (g x d_i,i+1) / |g x d_i,i+1|: the horizontal distance of the centre of mass
from the vertical "stability plane" through two adjacent footpads i, i+1 (Fig. 3-10), positive
while the COM is inside the footprint polygon. The lander's stability is the minimum over the
n planes (eq. 6.12 takes the minimum over time as well). Pads are numbered counter-clockwise
seen from above (legs at increasing azimuth, ``landsafe.lander.geometry``).

On flat ground with the COM on the axis this is r_FP cos(pi/n); tilting the lander about the
line through two pads (2-2 orientation) it reaches 0 at arctan(r_FP cos(pi/n) / h_COM), about
the line through the COM's foot perpendicular to a diagonal (1-2-1) at arctan(r_FP / h_COM)
(Table 5-6 note 1: 52.5 deg for the LEM).
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def stability_distance_kernel(com, pads) -> float:
    """min_i d_stab,i [m] for COM (3,) and pad centres (n, 3) in the world frame (z up)."""
    n = pads.shape[0]
    best = np.inf
    for i in range(n):
        j = (i + 1) % n
        ex = pads[j, 0] - pads[i, 0]
        ey = pads[j, 1] - pads[i, 1]
        norm = np.sqrt(ex * ex + ey * ey)
        if norm <= 0.0:
            continue
        # z x e / |z x e|: inward horizontal normal of the counter-clockwise edge i -> i+1
        d = ((com[0] - pads[i, 0]) * (-ey) + (com[1] - pads[i, 1]) * ex) / norm
        if d < best:
            best = d
    return best


def stability_distance(com, pads) -> float:
    """Eq. 3.10 / 6.12 (minimum over the leg-pair planes) [m]; ``com`` (3,), ``pads`` (n, 3) [m]."""
    pads = np.ascontiguousarray(pads, dtype=float)
    if pads.ndim != 2 or pads.shape[1] != 3 or pads.shape[0] < 3:
        raise ValueError(f"pads must be an (n >= 3, 3) array of footpad centres, got shape {pads.shape}")
    return float(stability_distance_kernel(np.ascontiguousarray(com, dtype=float), pads))
