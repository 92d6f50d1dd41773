"""The pivot-energy diagnostic (landsafe.touchdown.validation.pivot_energy): closed forms of a
rigidly translating lander about its leading-pad line, and the drop-test 2 leading impact."""

from __future__ import annotations

import math

import numpy as np
import pytest

from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.plant import C_PB, build_model
from landsafe.touchdown.simulate import attitude_matrix, _rot_to_quat
from landsafe.touchdown.validation.drop_tests import DROP_TESTS, drop_test_setup
from landsafe.touchdown.validation.pivot_energy import line_energy, pivot_energy


def test_line_energy_of_a_translating_lander_in_the_2_2_mode(lem4c):
    """Level 2-2 lander (Phi = -45 deg, legs 1, 2 towards +x) translating at (v_h, 0, -v_v):
    L_e = m (h v_h - a v_v) about the line of pads 1-2 (h, a: COM height above and horizontal
    distance inside that line), I_e = e.I_com.e + m (a^2 + h^2), E_b = m g (sqrt(a^2 + h^2) - h)."""
    model = build_model(lem4c)
    plant, ctx = model.plant, model.context
    r_wp = attitude_matrix(math.radians(-45.0), 0.0, 0.0)
    v_h, v_v, g = 1.0, 3.0, 9.81
    x = model.default_state()
    x[0:4] = _rot_to_quat(r_wp)
    x[model.nq + 3:model.nq + 6] = [v_h, 0.0, -v_v]
    plant.SetPositionsAndVelocities(ctx, x)
    pads = model.foot_nominal @ r_wp.T
    com = plant.CalcCenterOfMassPositionInWorld(ctx)
    m = plant.CalcTotalMass(ctx)
    h = com[2] - pads[0, 2]
    a = pads[0, 0] - com[0]
    assert a > 0.5 and h > 0.5 and abs(pads[0, 0] - pads[1, 0]) < 1e-12
    l_e, spin, i_e, e_rot, barrier = line_energy(plant, ctx, pads[0], pads[1], g, pads.mean(axis=0))
    assert l_e == pytest.approx(m * (h * v_h - a * v_v), rel=1e-9)
    assert spin == pytest.approx(0.0, abs=1e-9)
    # the line taken the other way round keeps the signs
    assert line_energy(plant, ctx, pads[1], pads[0], g, pads.mean(axis=0))[0] == pytest.approx(l_e)
    e_line = (pads[1] - pads[0]) / np.linalg.norm(pads[1] - pads[0])
    e_body = C_PB.T @ (r_wp.T @ e_line)
    _, _, inertia_com = model.mass_properties()  # (resets the plant context)
    assert i_e == pytest.approx(e_body @ inertia_com @ e_body + m * (a * a + h * h), rel=1e-9)
    assert barrier == pytest.approx(m * g * (math.hypot(a, h) - h), rel=1e-9)
    assert e_rot == pytest.approx(l_e ** 2 / (2 * i_e))


def test_drop_test_2_leading_impact(lem4c):
    """At the leading pads' contact of test 2 the lander turns towards the 1-2 line with most of
    its momentum as body spin (docs/touchdown.md: about 300 N m s; tipping needs E_rot > E_b)."""
    terrain, cond, mu = drop_test_setup(lem4c, DROP_TESTS[2], ValidationConfig())
    res = pivot_energy(lem4c, terrain, cond, "R", "E", TouchdownConfig(t_max=0.5), mu)
    assert res.edge == (1, 2)
    assert 0.08 < res.time < 0.2                          # thesis 5.2.3: 0.14 s
    assert res.angular_momentum > 0.0 and res.spin > 0.0
    assert res.ratio == pytest.approx(res.rotational_energy / res.barrier)
