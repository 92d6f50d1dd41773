"""Verification cases with exact answers (issue item 9), short simulations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from landsafe.touchdown import GRAVITY, MEASURES, TouchdownConditions, simulate_touchdown
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.plant import build_model
from landsafe.touchdown.simulate import _Run
from landsafe.touchdown.slots import LO_EXT, LO_STROKE, O_N_ACTIVE, OUT_LEG, OUT_PER_LEG
from landsafe.touchdown.stability_distance import stability_distance
from landsafe.touchdown.terrain import plane_terrain


def test_free_fall(lem4c):
    settings = TouchdownConfig(initial_gap=0.5, t_max=0.2)
    cond = TouchdownConditions(v_vertical=1.0, v_horizontal=0.3)
    model = build_model(lem4c)
    g = GRAVITY["L"]
    z0 = _Run(model, plane_terrain(0.0), cond, None, g, settings, None).x[6]
    res = simulate_touchdown(lem4c, plane_terrain(0.0), cond, "R", "L", settings)
    assert res.status == "failed" and "no ground contact" in res.reason
    assert set(res.measures) == set(MEASURES)
    x, n, dt = res.final_state, res.steps, settings.dt
    nq = model.nq
    # the step is exact for constant acceleration: v_n = v_0 - g n dt and, with the theta-point
    # velocity w_k = v_k - theta g dt, z_n = z_0 + dt sum w_k
    theta = settings.theta
    assert x[nq + 5] == pytest.approx(-1.0 - g * n * dt, abs=1e-12)
    assert x[6] == pytest.approx(z0 - n * dt - g * dt * dt * (n * (n - 1) / 2 + theta * n), abs=1e-12)
    assert x[4] == pytest.approx(0.3 * n * dt, abs=1e-12) and x[nq + 3] == pytest.approx(0.3, abs=1e-12)
    assert np.allclose(x[nq:nq + 3], 0.0, atol=1e-12)  # no spurious rotation
    assert np.allclose(x[nq + 6:], 0.0, atol=1e-12)  # uniform gravity moves no joint


def _elastic(spec):
    data = spec.model_dump()
    for stage in data["primary_absorber"]["stages"]:
        stage["limit_force"] = 1e9
    data["primary_absorber"]["friction"] = 0.0
    data["secondary_absorber"].update(tension_a=1e9, compression_a=1e9)
    return type(spec).model_validate(data)


def _energy(run, model, spec, g):
    plant, ctx = model.plant, model.context
    plant.SetPositionsAndVelocities(ctx, run.x)
    legs = run.out[OUT_LEG:].reshape(model.n_legs, OUT_PER_LEG)
    springs = (0.5 * spec.primary_absorber.stiffness * np.sum(np.clip(legs[:, LO_STROKE], 0.0, None) ** 2)
               + 0.5 * spec.secondary_absorber.stiffness * np.sum(legs[:, LO_EXT:LO_EXT + 2] ** 2))
    return (plant.CalcKineticEnergy(ctx) + g * model.total_mass * plant.CalcCenterOfMassPositionInWorld(ctx)[2]
            + springs)


def test_frictionless_elastic_drop_conserves_energy(lem4c):
    spec = _elastic(lem4c)
    model = build_model(spec)
    g = GRAVITY["L"]
    settings = TouchdownConfig(dt=5e-5, theta=0.5, contact_damping_ratio=0.0, strut_damping_ratio=0.0,
                               strut_friction=False, contact_stiffness=2e7)
    run = _Run(model, plane_terrain(0.0), TouchdownConditions(v_vertical=2.0), None, g, settings, 0.0)
    plant, ctx = model.plant, model.context
    e0 = None
    touched = False
    for _ in range(int(0.5 / settings.dt)):
        assert run.advance(1) == (0, 1)
        in_contact = run.out[O_N_ACTIVE] > 0
        if e0 is None:
            e0 = _energy(run, model, spec, g)
        touched |= in_contact
        if touched and not in_contact:  # bounced off: all the energy is back in motion/springs
            break
    assert touched and not in_contact
    assert _energy(run, model, spec, g) == pytest.approx(e0, rel=0.01)


@pytest.fixture(scope="module")
def vertical_drop(lem4c):
    return simulate_touchdown(lem4c, plane_terrain(0.0), TouchdownConditions(v_vertical=3.0), "R", "E",
                              TouchdownConfig(t_max=1.5), record=True)


def test_symmetric_vertical_drop_equal_strokes(vertical_drop):
    ds = vertical_drop.timeseries
    peaks = ds.primary_stroke.max("time").values
    assert peaks.min() > 0.01
    assert np.ptp(peaks) < 1e-6 * peaks.max()
    sec = ds.secondary_extension.max("time").values.ravel()
    assert np.ptp(sec) < 1e-6 * max(abs(sec).max(), 1e-9)
    assert abs(float(ds.x[-1])) < 1e-9 and abs(float(ds.y[-1])) < 1e-9


def test_at_rest_stability_distance_is_geometric(vertical_drop, lem4c):
    res = vertical_drop
    assert res.status == "stable" and math.isfinite(res.measures["time_to_rest"])
    ds = res.timeseries
    d_end = float(ds.stability_distance[-1])
    legs = res.timeseries
    model = build_model(lem4c)
    plant, ctx = model.plant, model.context
    plant.SetPositionsAndVelocities(ctx, res.final_state)
    com = plant.CalcCenterOfMassPositionInWorld(ctx)
    pads = np.array([plant.GetBodyByName(f"lower_{i + 1}").EvalPoseInWorld(ctx).multiply(
        [0.0, 0.0, -model.legs[i, 12]]) for i in range(model.n_legs)])
    assert d_end == pytest.approx(stability_distance(com, pads), abs=2e-3)  # one step apart
    r_now = float(np.mean(np.hypot(pads[:, 0] - com[0], pads[:, 1] - com[1])))
    assert d_end == pytest.approx(r_now * math.cos(math.pi / 4), abs=2e-3)
    assert len(legs.time) > 10


@pytest.mark.parametrize("mu, holds", [(0.5, True), (0.2, False)])
def test_gentle_set_down_on_15_deg_slope(lem4c, mu, holds):
    """Static friction holds up to arctan(mu): 26.6 deg for mu = 0.5; mu = 0.2 < tan 15 deg slides.

    Set down with zero speed, touching, thrust axis along the slope normal, lunar gravity; the
    rest criterion is held off (rest_hold > t_max) so the run lasts 3 s and any creep shows."""
    cond = TouchdownConditions(v_vertical=0.0, yaw=math.radians(-15.0))  # Psi < 0 tilts downhill
    settings = TouchdownConfig(t_max=3.0, rest_hold=5.0, initial_gap=0.0)
    res = simulate_touchdown(lem4c, plane_terrain(15.0), cond, "R", "L", settings, record=True, mu=mu)
    assert res.status == "stable"
    ds = res.timeseries
    speed = np.hypot(ds.vx.values, ds.vy.values)
    if holds:
        assert res.measures["final_drift"] < 1e-3           # m, over 3 s
        assert speed[-200:].max() < 1e-3                      # m/s: no creep
    else:
        # sliding: a = g (sin S - mu cos S) = 0.106 m/s2 -> ~0.48 m in 3 s
        assert 0.3 < res.measures["final_drift"] < 0.6


_WALKS = pytest.mark.xfail(strict=True, reason="issue #17 item 7: set down at 0.05-0.5 m/s the stated lander hops on "
                           "its undamped elastic legs and walks 50-320 mm down the slope, in the Drake engine too "
                           "(docs/touchdown.md, Open: the set-down ladder)")


@pytest.mark.parametrize("v_sink, gap", [(0.0, 1e-3), pytest.param(0.05, 1e-3, marks=_WALKS),
                                         pytest.param(0.2, 1e-3, marks=_WALKS), pytest.param(0.5, 1e-3, marks=_WALKS)])
def test_set_down_ladder_stays_put_on_15_deg_slope(lem4c, v_sink, gap):
    """The set-down ladder: a set-down up to 0.5 m/s (at most 39 J) on a 15 deg slope that static
    friction holds (mu 0.5, up to 26.6 deg) should not move the 311 kg lander by more than 20 mm
    in 3 s. Strict xfail where it walks (both engines): it flags any change of these dynamics."""
    cond = TouchdownConditions(v_vertical=v_sink, yaw=math.radians(-15.0))
    settings = TouchdownConfig(t_max=3.0, rest_hold=5.0, initial_gap=gap)
    res = simulate_touchdown(lem4c, plane_terrain(15.0), cond, "R", "L", settings, mu=0.5)
    assert res.measures["final_drift"] < 0.02


def test_invalid_and_diverging_inputs_never_raise_in_a_campaign(lem4c):
    res = simulate_touchdown(lem4c, plane_terrain(0.0), TouchdownConditions(v_vertical=float("nan")), "R", "L",
                             TouchdownConfig(t_max=0.05))
    assert res.status == "failed" and all(math.isnan(v) for v in res.measures.values())
    with pytest.raises(ValueError, match="soil"):
        simulate_touchdown(lem4c, plane_terrain(0.0), TouchdownConditions(), "X", "L")


def test_deterministic(lem4c):
    cond = TouchdownConditions(v_vertical=2.0, v_horizontal=0.7, azimuth=0.4, roll=0.3, pitch=0.05, yaw=-0.03)
    a = simulate_touchdown(lem4c, plane_terrain(10.0), cond, "R", "L", TouchdownConfig(t_max=0.4))
    b = simulate_touchdown(lem4c, plane_terrain(10.0), cond, "R", "L", TouchdownConfig(t_max=0.4))
    assert a.status == b.status
    np.testing.assert_equal(a.measures, b.measures)  # bit-identical; NaN (not at rest) equals NaN


def test_engine_thrust_equal_to_weight_hovers(lem4c):
    """Eq. 3.9 before MECO: F_THRUST = W (hover default) cancels gravity exactly."""
    data = lem4c.model_dump()
    data["engine"] = {"enabled": True, "thrust": None, "meco_delay": 0.05, "decay_time": 0.1}
    spec = type(lem4c).model_validate(data)
    settings = TouchdownConfig(initial_gap=0.1, t_max=0.3)
    model = build_model(spec)
    x0 = _Run(model, plane_terrain(0.0), TouchdownConditions(), None, GRAVITY["L"], settings, None).x
    plant, ctx = model.plant, model.context
    plant.SetPositionsAndVelocities(ctx, x0)
    com0 = plant.CalcCenterOfMassPositionInWorld(ctx)
    res = simulate_touchdown(spec, plane_terrain(0.0), TouchdownConditions(), "R", "L", settings)
    assert res.reason == "no ground contact within t_max"
    plant.SetPositionsAndVelocities(ctx, res.final_state)
    # the legs settle on their stops under the thrust/weight split; the COM does not move
    assert np.allclose(plant.CalcCenterOfMassPositionInWorld(ctx), com0, atol=1e-9)
    assert res.final_state[6] == pytest.approx(x0[6], abs=1e-4)
