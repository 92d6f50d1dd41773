"""The step's linear system with unilateral contacts: a monotone active-set iteration.

Each step of ``kernel`` solves the SPD system A w = b for the theta-point velocity w (see its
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
from landsafe.touchdown.slots import (CT_C, CT_F, CT_F0, CT_GAP, CT_K, CT_KIND, CT_ON, CT_RELEASED, CT_SIZE,
                                      CT_USED)

ACTIVE_SET_ITERATIONS = 8
"""Upper bound of active-set passes per solve (each switch is one-way, so it ends sooner)."""


@numba.njit(cache=True)
def solve_unilateral_into(a_base, a_act, rhs_base, w, v, dt, theta, c_rows, contacts):
    """Active-set solve of the step's linear system with unilateral contacts: rigid contacts
    f+ = -k (gap + dt J v+) - c J v+ kept while compressive, added when predicted to penetrate;
    soil contacts linearised about their law's force f0, dropped when they would pull. The unknown
    is the theta-point velocity w (= v+ for theta = 1), see ``kernel._step``; it is written into
    ``w``, the contact forces into ``contacts[CT_F]`` (table layout ``slots.CT_*``, one column per
    contact with its Jacobian row in ``c_rows``), and ``a_act`` is scratch. Allocates nothing;
    returns the number of linear solves."""
    n_c = c_rows.shape[0]
    nv = w.shape[0]
    c_on = contacts[CT_ON]
    c_released = contacts[CT_RELEASED]
    f_new = contacts[CT_F]
    for c in range(n_c):
        c_released[c] = 0.0
        f_new[c] = 0.0
    n_solves = 0
    for _ in range(ACTIVE_SET_ITERATIONS):
        for a in range(nv):
            w[a] = rhs_base[a]
            for b in range(nv):
                a_act[a, b] = a_base[a, b]
        for c in range(n_c):
            if contacts[CT_USED, c] != 0.0 and c_on[c] != 0.0:
                jr = c_rows[c]
                add_outer(a_act, jr, jr, dt * (theta * dt * contacts[CT_K, c] + contacts[CT_C, c]))
                if contacts[CT_KIND, c] == 0.0:
                    scale = dt * contacts[CT_K, c] * contacts[CT_GAP, c]
                    for a in range(nv):
                        w[a] -= scale * jr[a]
                else:
                    scale = dt * (contacts[CT_F0, c] + contacts[CT_C, c] * dot(jr, v))
                    for a in range(nv):
                        w[a] += scale * jr[a]
        spd_solve_into(a_act, w)
        n_solves += 1
        changed = False
        for c in range(n_c):
            if contacts[CT_USED, c] == 0.0:
                continue
            gap, k, damp = contacts[CT_GAP, c], contacts[CT_K, c], contacts[CT_C, c]
            rate = dot(c_rows[c], w)
            on = c_on[c] != 0.0
            if contacts[CT_KIND, c] == 0.0:
                f = -k * (gap + theta * dt * rate) - damp * rate
                want = f > 0.0 if on else gap + dt * rate < 0.0
            else:
                f = contacts[CT_F0, c] - (theta * dt * k + damp) * rate + damp * dot(c_rows[c], v)
                want = on and f > 0.0
            # monotone switching, so that the iteration ends and identical pads take identical
            # branches: a closing gap, once added, stays for this step; a penetrating contact
            # that would pull is released and stays released
            if want and not on and c_released[c] == 0.0:
                c_on[c] = 1.0
                changed = True
            elif not want and on and gap < 0.0:
                c_on[c] = 0.0
                c_released[c] = 1.0
                changed = True
            f_new[c] = f if (c_on[c] != 0.0 and f > 0.0) else 0.0
        if not changed:
            break
    return n_solves


@numba.njit(cache=True)
def solve_unilateral(a_base, rhs_base, v, dt, theta, c_used, c_on, c_rows, c_gap, c_k, c_c, c_kind, c_f0, n_solves):
    """``solve_unilateral_into`` on contacts given as separate arrays (c_used, c_on boolean, c_kind
    0 rigid / 1 soil); updates c_on and n_solves[0], returns (w, contact forces)."""
    n_c = c_used.shape[0]
    contacts = np.zeros((CT_SIZE, n_c))
    for c in range(n_c):
        contacts[CT_GAP, c] = c_gap[c]
        contacts[CT_K, c] = c_k[c]
        contacts[CT_C, c] = c_c[c]
        contacts[CT_F0, c] = c_f0[c]
        contacts[CT_KIND, c] = c_kind[c]
        contacts[CT_USED, c] = 1.0 if c_used[c] else 0.0
        contacts[CT_ON, c] = 1.0 if c_on[c] else 0.0
    w = np.empty_like(v)
    n_solves[0] += solve_unilateral_into(a_base, np.empty_like(a_base), rhs_base, w, v, dt, theta, c_rows, contacts)
    for c in range(n_c):
        c_on[c] = contacts[CT_ON, c] != 0.0
    return w, contacts[CT_F].copy()


@numba.njit(cache=True)
def spd_solve_into(a_mat, y):
    """Solve a_mat x = y in place for the symmetric positive definite step matrix: a_mat is
    overwritten by its Cholesky factor (lower triangle), y by x (a hand-written kernel is several
    times faster than LAPACK's call overhead at n = 18). y becomes NaN if a_mat is not positive
    definite."""
    n = a_mat.shape[0]
    lo = a_mat
    for j in range(n):
        d = lo[j, j]
        for k in range(j):
            d -= lo[j, k] * lo[j, k]
        if not d > 0.0:
            y[:] = np.nan
            return
        d = math.sqrt(d)
        lo[j, j] = d
        for i in range(j + 1, n):
            acc = lo[i, j]
            for k in range(j):
                acc -= lo[i, k] * lo[j, k]
            lo[i, j] = acc / d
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


@numba.njit(cache=True)
def spd_solve(a_mat, rhs):
    """``spd_solve_into`` on copies: returns x of a_mat x = rhs (NaN if not positive definite)."""
    y = rhs.copy()
    spd_solve_into(a_mat.copy(), y)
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
