"""The normal equations of the mean plane z = g_x x + g_y y + b (thesis 7.2, eq. 7.2-7.4).

Shared by the moving-window filter (:mod:`landsafe.terrain.robust_plane`) and the unit-noise
Monte Carlo that calibrates its sigmas (:mod:`landsafe.terrain.sigma_calibration`): both must
solve the same arithmetic, so it lives once, here.
"""

from __future__ import annotations

import math

import numba

__all__ = ["cofactors", "solve_normal", "least_squares"]


@numba.njit(cache=True, nogil=True, inline="always", error_model="numpy")
def cofactors(sxx, sxy, sx, syy, sy, s1):
    """Cofactors (c00, c01, c02, c11, c12, c22) and determinant of the symmetric X^T X (eq. 7.4)."""
    c00 = syy * s1 - sy * sy
    c01 = sy * sx - sxy * s1
    c02 = sxy * sy - syy * sx
    c11 = sxx * s1 - sx * sx
    c12 = sxy * sx - sxx * sy
    c22 = sxx * syy - sxy * sxy
    return c00, c01, c02, c11, c12, c22, sxx * c00 + sxy * c01 + sx * c02


@numba.njit(cache=True, nogil=True, error_model="numpy")
def solve_normal(sxx, sxy, sx, syy, sy, s1, sxz, syz, sz, inv):
    """Inverse of the symmetric X^T X (eq. 7.4) into ``inv``; returns k = (g_x, g_y, b) or NaNs."""
    c00, c01, c02, c11, c12, c22, det = cofactors(sxx, sxy, sx, syy, sy, s1)
    scale = sxx * syy * s1
    if not (det > 1e-9 * scale):  # collinear or too few nodes
        return math.nan, math.nan, math.nan
    f = 1.0 / det
    inv[0, 0], inv[0, 1], inv[0, 2] = c00 * f, c01 * f, c02 * f
    inv[1, 0], inv[1, 1], inv[1, 2] = c01 * f, c11 * f, c12 * f
    inv[2, 0], inv[2, 1], inv[2, 2] = c02 * f, c12 * f, c22 * f
    gx = inv[0, 0] * sxz + inv[0, 1] * syz + inv[0, 2] * sz
    gy = inv[1, 0] * sxz + inv[1, 1] * syz + inv[1, 2] * sz
    b = inv[2, 0] * sxz + inv[2, 1] * syz + inv[2, 2] * sz
    return gx, gy, b


@numba.njit(cache=True, nogil=True, error_model="numpy")
def least_squares(w, x, y, use, inv):
    """Least-squares plane (g_x, g_y, b) of the heights ``w`` at nodes (x, y) where ``use`` is
    set (eq. 7.2-7.4), (X^T X)^-1 into ``inv``; NaNs when fewer than three non-collinear nodes."""
    sxx = sxy = sx = syy = sy = s1 = sxz = syz = sz = 0.0
    for k in range(w.size):
        # branch-free (outliers fall at random): a node not used adds exact zeros
        u = 1.0 if use[k] else 0.0
        xk, yk, zk = x[k] * u, y[k] * u, w[k] * u
        sxx += xk * x[k]
        sxy += xk * y[k]
        sx += xk
        syy += yk * y[k]
        sy += yk
        s1 += u
        sxz += xk * w[k]
        syz += yk * w[k]
        sz += zk
    return solve_normal(sxx, sxy, sx, syy, sy, s1, sxz, syz, sz, inv)
