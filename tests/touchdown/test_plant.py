"""The Drake plant equals the analytic lander model: mass properties, kinematics, Jacobians."""

from __future__ import annotations

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable

from landsafe.lander import mass_properties
from landsafe.touchdown.plant import C_PB, L_LEN, build_model
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.kinematics import jacobian_row, leg_kinematics, quat_rotation
from landsafe.touchdown.simulate import TouchdownConditions, _Run
from landsafe.touchdown.slots import O_COM
from landsafe.touchdown.terrain import plane_terrain


def test_plant_mass_properties_equal_analytic(any_lander):
    mp = mass_properties(any_lander)
    mass, com, inertia = build_model(any_lander).mass_properties()
    assert abs(mass - mp.mass) < 1e-9 * mp.mass
    assert np.allclose(com, mp.com, atol=1e-9)
    assert np.allclose(inertia, mp.inertia, rtol=1e-9, atol=1e-9)


def test_lem4c_matches_table_5_1(lem4c):
    mass, com, inertia = build_model(lem4c).mass_properties()
    assert abs(mass - 310.9) / 310.9 < 0.05          # Table 5-1 numerical column
    assert abs(inertia[0, 0] - 146.1) / 146.1 < 0.05
    assert abs(com[0] - 0.118) / 0.118 < 0.05


def test_model_is_cached(lem4c):
    assert build_model(lem4c) is build_model(lem4c)


def _random_state(model, seed):
    rng = np.random.default_rng(seed)
    x = model.default_state()
    quat = rng.normal(size=4)
    x[0:4] = quat / np.linalg.norm(quat)
    x[4:7] = rng.normal(size=3)
    for i in range(model.n_legs):
        for k in range(3):
            x[model.index[i, k]] = 0.2 * rng.normal()
    return x


def test_kernel_kinematics_and_jacobians_equal_drake(any_lander):
    model = build_model(any_lander)
    plant, ctx = model.plant, model.context
    x = _random_state(model, 3)
    plant.SetPositionsAndVelocities(ctx, x)
    q = x[:model.nq]
    r_wp = quat_rotation(*q[:4])
    p_p = q[4:7].copy()
    assert np.allclose(r_wp, plant.GetBodyByName("platform").EvalPoseInWorld(ctx).rotation().matrix())
    for i in range(model.n_legs):
        hip, _, a0, a1, ez = leg_kinematics(q, model.legs, model.index, r_wp, p_p, i)
        foot = hip - (model.legs[i, L_LEN] - q[model.index[i, 2]]) * ez
        lower = plant.GetBodyByName(f"lower_{i + 1}")
        p_l = lower.EvalPoseInWorld(ctx).inverse().multiply(foot)
        assert np.allclose(p_l[:2], 0.0, atol=1e-12)  # the pad joint lies on the strut axis
        jac = plant.CalcJacobianTranslationalVelocity(ctx, JacobianWrtVariable.kV, lower.body_frame(), p_l,
                                                      plant.world_frame(), plant.world_frame())
        mine = np.array([jacobian_row(model.nv, foot, e, 2, p_p, hip, a0, a1, ez, model.index[i, 3:6]) for e in np.eye(3)])
        assert np.allclose(jac, mine, atol=1e-12)
    # the kernel's system COM (stability distance) at the same state
    run = _Run(model, plane_terrain(0.0), TouchdownConditions(), None, 1.62, TouchdownConfig(), None)
    run.x[:] = x
    com_drake = plant.CalcCenterOfMassPositionInWorld(ctx)
    run.advance(1)
    assert np.allclose(run.out[O_COM:O_COM + 3], com_drake, atol=1e-12)


def test_kernel_gravity_forces_equal_drake(any_lander):
    """The kernel assembles sum_b m_b J_b^T g itself; Drake's CalcGravityGeneralizedForces is the oracle.

    Deployed legs (no strut force) on a tilted, resting platform far above the ground: one step of
    length dt from rest gives M w = dt tau_g up to dt^2 K (negligible at dt = 1e-9 s)."""
    model = build_model(any_lander)
    plant, ctx = model.plant, model.context
    x = _random_state(model, 5)
    x[model.nq:] = 0.0
    for i in range(model.n_legs):
        for k in range(3):
            x[model.index[i, k]] = 0.0
    x[6] = 50.0
    settings = TouchdownConfig(dt=1e-9)
    run = _Run(model, plane_terrain(0.0), TouchdownConditions(), None, 1.62, settings, None)
    run.x[:] = x
    plant.SetPositionsAndVelocities(ctx, x)
    m = plant.CalcMassMatrix(ctx)
    assert run.advance(1) == (0, 1)
    tau_kernel = m @ run.x[model.nq:] / settings.dt
    tau_drake = 1.62 * plant.CalcGravityGeneralizedForces(ctx)
    assert np.allclose(tau_kernel, tau_drake, rtol=1e-6, atol=1e-6 * np.abs(tau_drake).max())


def test_pads_on_footprint_circle(any_lander):
    model = build_model(any_lander)
    radii = np.hypot(model.foot_nominal[:, 0], model.foot_nominal[:, 1])
    assert np.allclose(radii, any_lander.footprint_diameter / 2)
    # the plant frame is the thesis body frame with renamed axes: leg 1 on body +y = plant +x
    assert np.allclose(C_PB @ np.array([0.0, 1.0, 0.0]), [1.0, 0.0, 0.0])
    assert model.foot_nominal[0, 0] > 0 and abs(model.foot_nominal[0, 1]) < 1e-12
