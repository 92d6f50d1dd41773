"""The kernel's equations of motion (``mass_matrix``) equal Drake's, and conserve momentum."""

from __future__ import annotations

import numpy as np

from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.kinematics import leg_frames
from landsafe.touchdown.mass_matrix import mass_matrix_and_bias
from landsafe.touchdown.plant import build_model
from landsafe.touchdown.simulate import TouchdownConditions, _Run
from landsafe.touchdown.terrain import plane_terrain


def _random_state(model, seed, rate=1.0):
    rng = np.random.default_rng(seed)
    x = model.default_state()
    quat = rng.normal(size=4)
    x[0:4] = quat / np.linalg.norm(quat)
    x[4:7] = rng.normal(size=3)
    x[model.nq:] = rate * rng.normal(size=model.nv)
    for i in range(model.n_legs):
        for k in range(3):
            x[model.index[i, k]] = 0.2 * rng.normal()  # tilted legs, stroked or extended struts
    return x


def _kernel(model, x):
    q = x[:model.nq]
    return mass_matrix_and_bias(q, x[model.nq:], model.legs, model.index, leg_frames(q, model.legs, model.index),
                                model.platform_mass, model.platform_com, model.platform_inertia.reshape(-1))


def test_mass_matrix_and_bias_equal_drake(any_lander):
    model = build_model(any_lander)
    plant, ctx = model.plant, model.context
    for seed in range(4):
        x = _random_state(model, seed)
        plant.SetPositionsAndVelocities(ctx, x)
        m_drake, cv_drake = plant.CalcMassMatrix(ctx), plant.CalcBiasTerm(ctx)
        m_mat, cv = _kernel(model, x)
        assert np.allclose(m_mat, m_drake, rtol=0, atol=1e-12 * np.abs(m_drake).max())
        assert np.allclose(cv, cv_drake, rtol=0, atol=1e-12 * np.abs(cv_drake).max())


def test_bias_is_quadratic_in_the_velocities(lem4c):
    """C(q, v) v holds only velocity products: it vanishes at rest and scales with the square of v."""
    model = build_model(lem4c)
    x = _random_state(model, 7)
    rest = x.copy()
    rest[model.nq:] = 0.0
    assert np.all(_kernel(model, rest)[1] == 0.0)
    fast = x.copy()
    fast[model.nq:] *= 3.0
    assert np.allclose(_kernel(model, fast)[1], 9.0 * _kernel(model, x)[1], rtol=1e-12, atol=1e-9)


def _momentum_drift(model, x, g, dt, duration=0.2):
    """Relative change of angular momentum about the system COM and of linear momentum minus M g t."""
    plant, ctx = model.plant, model.context
    settings = TouchdownConfig(dt=dt, theta=0.5, strut_friction=False)
    run = _Run(model, plane_terrain(0.0), TouchdownConditions(), None, g, settings, None)
    run.x[:] = x

    def momentum():
        plant.SetPositionsAndVelocities(ctx, run.x)
        h = plant.CalcSpatialMomentumInWorldAboutPoint(ctx, plant.CalcCenterOfMassPositionInWorld(ctx))
        return h.rotational().copy(), h.translational().copy()

    l0, p0 = momentum()
    n = int(round(duration / dt))
    assert run.advance(n) == (0, n)
    l1, p1 = momentum()
    p_expected = p0 + model.total_mass * g * duration * np.array([0.0, 0.0, -1.0])
    return np.linalg.norm(l1 - l0) / np.linalg.norm(l0), np.linalg.norm(p1 - p_expected) / np.linalg.norm(p0)


def test_free_flight_conserves_momentum(lem4c):
    """A tumbling lander in lunar gravity far above the ground, legs ringing on their rods and
    honeycombs (internal forces): the angular momentum about the system COM (Drake's measurement)
    stays constant and the linear momentum grows by M g t, up to the step's first-order error
    (M and C v taken at the start of each step), which halves with dt."""
    model = build_model(lem4c)
    x = _random_state(model, 11, rate=0.5)
    for i in range(model.n_legs):
        for k in range(3):
            x[model.index[i, k]] = 0.0
    x[6] = 100.0
    coarse = _momentum_drift(model, x, 1.62, 2e-4)
    fine = _momentum_drift(model, x, 1.62, 1e-4)
    for c, f in zip(coarse, fine):
        assert f < 5e-5
        assert 0.4 < f / c < 0.6
