"""Leg statics (``landsafe.lander.leg_statics``) against the plant's generalised forces."""

from __future__ import annotations

import numpy as np
import pytest

from landsafe.lander.leg_statics import leg_statics, secondary_forces
from landsafe.lander.geometry import leg_points
from landsafe.touchdown.kinematics import jacobian_row, leg_kinematics, quat_rotation
from landsafe.touchdown.plant import C_PB, L_JLOW, L_JUNC, L_LEN, build_model


def _generalised(model, point, force, body, kin, iv):
    """J(point)^T force over the leg's three coordinates (universal q0, q1, stroke)."""
    hip, _, a0, a1, ez = kin
    mag = np.linalg.norm(force)
    row = jacobian_row(model.nv, point, force / mag, body, np.zeros(3), hip, a0, a1, ez, iv)
    return mag * row[iv]


def test_forces_balance_the_plants_joint_coordinates(any_lander):
    """With the statics' secondary forces the pad force does no virtual work on the universal joint
    (generalised forces from the plant's Jacobian rows, themselves checked against Drake), and the
    generalised force on the stroke equals the primary compression."""
    model = build_model(any_lander)
    x = model.default_state()
    q = x[:model.nq]
    kin = leg_kinematics(q, model.legs, model.index, quat_rotation(*q[:4]), q[4:7].copy(), 0)
    hip, _, _, _, ez = kin
    iv = model.index[0, 3:6]
    on_lower = model.legs[0, L_JLOW] != 0.0
    pad = hip - model.legs[0, L_LEN] * ez
    knee = hip + (-model.legs[0, L_JUNC]) * ez
    pad_force_b = np.array([1.0, 0.3, -0.2]) * 1000.0  # body frame (x up), mostly vertical
    t_a, t_b, axial = secondary_forces(any_lander, pad_force_b)
    total = _generalised(model, pad, C_PB @ pad_force_b, 2, kin, iv)
    junction = C_PB @ np.array(leg_points(any_lander)[0].junction)
    assert np.allclose(knee, junction, atol=1e-12)
    for t, attachment in zip((t_a, t_b), leg_points(any_lander)[0].secondary_attachments):
        u = C_PB @ np.array(attachment) - junction
        total += _generalised(model, junction, t * u / np.linalg.norm(u), 2 if on_lower else 1, kin, iv)
    assert np.allclose(total[:2], 0.0, atol=1e-9 * 1000.0)
    assert total[2] == pytest.approx(axial, rel=1e-12)


def test_axial_pad_force_loads_no_secondary_strut(lem4c):
    axis = np.array(leg_points(lem4c)[0].axis)
    t_a, t_b, axial = secondary_forces(lem4c, -2000.0 * axis)  # along the strut, towards the attachment
    assert abs(t_a) < 1e-9 and abs(t_b) < 1e-9
    assert axial == pytest.approx(2000.0)


def test_design_check_scales_with_the_crush_limit(lem4c):
    base = leg_statics(lem4c)
    data = lem4c.model_dump()
    for stage in data["primary_absorber"]["stages"]:  # stages must keep rising
        stage["limit_force"] *= 2.0
    doubled = leg_statics(type(lem4c).model_validate(data))
    assert doubled.yield_ratio == pytest.approx(2.0 * base.yield_ratio, rel=1e-12)
    assert base.secondary_per_vertical[0] == pytest.approx(base.secondary_per_vertical[1], rel=1e-12)  # symmetric V
