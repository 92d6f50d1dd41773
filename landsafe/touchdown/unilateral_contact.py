"""The step's linear system with unilateral contacts: a monotone active-set iteration.

Each step of ``simulate`` solves the SPD system A w = b for the theta-point velocity w (see its
module docstring). The pad-ground and pad-obstacle contacts add, while active, their implicit
spring-damper to A and b; which are active is decided by an active-set iteration that adds a
contact predicted to penetrate and releases one that would pull, monotonically (a closing gap
once added stays for the step, a released contact stays released), so the iteration ends and
identical pads take identical branches. ``tests/touchdown/test_unilateral_contact.py``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from landsafe.touchdown.kinematics import dot

ACTIVE_SET_ITERATIONS = 8
"""Upper bound of active-set passes per solve (each switch is one-way, so it ends sooner)."""


@numba.njit(cache=True)
def solve_unilateral(a_base, rhs_base, v, dt, theta, c_used, c_on, c_rows, c_gap, c_k, c_c, c_kind, c_f0, n_solves):
    """Active-set solve of the step's linear system with unilateral contacts: rigid contacts
    f+ = -k (gap + dt J v+) - c J v+ kept while compressive, added when predicted to penetrate;
    soil contacts linearised about their law's force f0, dropped when they would pull. The unknown
    is the theta-point velocity w (= v+ for theta = 1), see ``simulate._step``."""
    n_c = c_used.shape[0]
    f_new = np.zeros(n_c)
    v_new = v.copy()
    c_released = np.zeros(n_c, dtype=np.bool_)
    for _ in range(ACTIVE_SET_ITERATIONS):
        a_mat = a_base.copy()
        rhs = rhs_base.copy()
        for c in range(n_c):
            if c_used[c] and c_on[c]:
                jr = c_rows[c]
                add_outer(a_mat, jr, jr, dt * (theta * dt * c_k[c] + c_c[c]))
                if c_kind[c] == 0:
                    rhs -= dt * c_k[c] * c_gap[c] * jr
                else:
                    rhs += dt * (c_f0[c] + c_c[c] * dot(jr, v)) * jr
        v_new = spd_solve(a_mat, rhs)
        n_solves[0] += 1
        changed = False
        for c in range(n_c):
            if not c_used[c]:
                continue
            rate = dot(c_rows[c], v_new)
            if c_kind[c] == 0:
                f = -c_k[c] * (c_gap[c] + theta * dt * rate) - c_c[c] * rate
                want = f > 0.0 if c_on[c] else c_gap[c] + dt * rate < 0.0
            else:
                f = c_f0[c] - (theta * dt * c_k[c] + c_c[c]) * rate + c_c[c] * dot(c_rows[c], v)
                want = c_on[c] and f > 0.0
            # monotone switching, so that the iteration ends and identical pads take identical
            # branches: a closing gap, once added, stays for this step; a penetrating contact
            # that would pull is released and stays released
            if want and not c_on[c] and not c_released[c]:
                c_on[c] = True
                changed = True
            elif not want and c_on[c] and c_gap[c] < 0.0:
                c_on[c] = False
                c_released[c] = True
                changed = True
            f_new[c] = f if (c_on[c] and f > 0.0) else 0.0
        if not changed:
            break
    return v_new, f_new


@numba.njit(cache=True)
def spd_solve(a_mat, rhs):
    """Solve a_mat x = rhs for the symmetric positive definite step matrix (in-place Cholesky;
    a hand-written kernel is several times faster than LAPACK's call overhead at n = 18).
    Returns a vector of NaN if the matrix is not positive definite."""
    n = a_mat.shape[0]
    lo = a_mat.copy()
    for j in range(n):
        d = lo[j, j]
        for k in range(j):
            d -= lo[j, k] * lo[j, k]
        if not d > 0.0:
            return np.full(n, np.nan)
        d = math.sqrt(d)
        lo[j, j] = d
        for i in range(j + 1, n):
            acc = lo[i, j]
            for k in range(j):
                acc -= lo[i, k] * lo[j, k]
            lo[i, j] = acc / d
    y = rhs.copy()
    for i in range(n):
        acc = y[i]
        for k in range(i):
            acc -= lo[i, k] * y[k]
        y[i] = acc / lo[i, i]
    for i in range(n - 1, -1, -1):
        acc = y[i]
        for k in range(i + 1, n):
            acc -= lo[k, i] * y[k]
        y[i] = acc / lo[i, i]
    return y


@numba.njit(cache=True)
def add_outer(a_mat, u, w, scale):
    """a_mat += scale * u w^T, skipping the zero entries of the sparse Jacobian rows."""
    nv = u.shape[0]
    for a in range(nv):
        if u[a] != 0.0:
            for b in range(nv):
                if w[b] != 0.0:
                    a_mat[a, b] += scale * u[a] * w[b]
