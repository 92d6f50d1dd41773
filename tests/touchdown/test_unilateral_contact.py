"""The step's SPD solve and the active-set contact iteration (``unilateral_contact``)."""

from __future__ import annotations

import numpy as np
import pytest

from landsafe.touchdown.unilateral_contact import spd_solve, solve_unilateral


def test_spd_solve_equals_lapack_and_flags_an_indefinite_matrix():
    rng = np.random.default_rng(0)
    b = rng.normal(size=(18, 18))
    a = b @ b.T + 18.0 * np.eye(18)
    rhs = rng.normal(size=18)
    assert np.allclose(spd_solve(a, rhs), np.linalg.solve(a, rhs), rtol=1e-12, atol=1e-12)
    a[3, 3] = -1.0
    assert np.all(np.isnan(spd_solve(a, rhs)))


def _one_mass(m, v, f_ext, gap, k, c, dt, theta):
    """A mass m [kg] at speed v [m/s] (+ = away from the ground) under f_ext [N], one rigid contact
    of gap [m] (< 0: penetrating), stiffness k, damping c: the step's system for w."""
    one = np.ones((1, 1))
    return dict(a_base=m / theta * one, rhs_base=np.array([m * v / theta + dt * f_ext]), v=np.array([v]), dt=dt,
                theta=theta, c_used=np.array([True]), c_on=np.array([gap + dt * v < 0.0]), c_rows=np.ones((1, 1)),
                c_gap=np.array([gap]), c_k=np.array([k]), c_c=np.array([c]), c_kind=np.array([0]),
                c_f0=np.zeros(1), n_solves=np.zeros(1, dtype=np.int64))


def test_contact_force_is_the_implicit_spring_damper():
    """(m / theta + dt (theta dt k + c)) w = m v / theta + dt (f_ext - k gap), f = -k (gap + theta dt w) - c w."""
    m, v, f_ext, gap, k, c, dt, theta = 12.4, -2.0, -500.0, -1e-4, 2e7, 3e3, 5e-4, 0.6
    w, f = solve_unilateral(**_one_mass(m, v, f_ext, gap, k, c, dt, theta))
    w_exact = (m * v / theta + dt * (f_ext - k * gap)) / (m / theta + dt * (theta * dt * k + c))
    assert w[0] == pytest.approx(w_exact, rel=1e-12)
    assert f[0] == pytest.approx(-k * (gap + theta * dt * w_exact) - c * w_exact, rel=1e-12)
    assert f[0] > 0.0


def test_contact_that_would_pull_is_released():
    """A pad leaving the ground fast from a shallow penetration: the spring-damper would pull, so
    the contact is dropped and the mass moves freely (no adhesion)."""
    m, v, f_ext, gap, k, c, dt, theta = 12.4, 3.0, 0.0, -1e-6, 2e7, 3e3, 5e-4, 0.6
    args = _one_mass(m, v, f_ext, gap, k, c, dt, theta)
    args["c_on"][0] = True
    w, f = solve_unilateral(**args)
    assert f[0] == 0.0
    assert w[0] == pytest.approx(v, rel=1e-12)
    assert not args["c_on"][0]


def test_approaching_contact_is_added_and_a_distant_one_ignored():
    m, k, c, dt, theta = 12.4, 2e7, 3e3, 5e-4, 0.6
    near = _one_mass(m, -2.0, 0.0, 5e-4, k, c, dt, theta)       # would pass the surface this step
    near["c_on"][0] = False
    _, f_near = solve_unilateral(**near)
    assert f_near[0] > 0.0 and near["c_on"][0]
    far = _one_mass(m, -2.0, 0.0, 0.1, k, c, dt, theta)         # 0.1 m away at 2 m/s
    w_far, f_far = solve_unilateral(**far)
    assert f_far[0] == 0.0 and w_far[0] == pytest.approx(-2.0)
