"""Rigid-ground pad contact (eq. 3.2, 3.3), strut friction (eq. 3.8), engine thrust (eq. 3.9)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from landsafe.lander import load_lander_spec
from landsafe.touchdown.engine_thrust import ENGINE_OFF, EngineParams, engine_thrust
from landsafe.touchdown.footpad_contact import (coulomb_friction, critical_damping, hertz_stiffness,
                                                penalty_stiffness, rigid_normal_force,
                                                stick_slip_friction)
from landsafe.touchdown.strut_friction import (MU_PRIMARY_STRUT, normal_force_on_axis,
                                               strut_friction_force)


def test_hertz_stiffness_eq_3_2():
    k = hertz_stiffness(0.15, 70e9, 0.33)
    assert k == pytest.approx(2 * 0.15 * 70e9 / (1 - 0.33 ** 2))
    assert k > 1e4 * 1.91e6   # Hertz (2.4e10 N/m) >> k_ps: why SPEC-INDEX allows a penalty value
    assert penalty_stiffness(1.91e6) == pytest.approx(1.91e7)


def test_normal_force_is_compressive_only():
    assert rigid_normal_force(-1e-3, -1.0, 1e7, 1e3) == 0.0
    assert rigid_normal_force(1e-3, 0.0, 1e7, 1e3) == pytest.approx(1e4)
    assert rigid_normal_force(1e-4, -5.0, 1e7, 1e3) == 0.0   # damping cannot pull
    assert rigid_normal_force(1e-4, 1.0, 1e7, 1e3) == pytest.approx(2e3)


def test_elastic_bounce_conserves_energy_without_damping():
    """A 100 kg pad dropped at 1 m/s on the undamped penalty spring leaves at 1 m/s."""
    m, k, dt = 100.0, 2e7, 1e-6
    x, v = 0.0, 1.0   # x = penetration
    while True:
        f = rigid_normal_force(x, v, k, 0.0)
        v -= f / m * dt
        x += v * dt
        if x < 0.0 and v < 0.0:
            break
    assert v == pytest.approx(-1.0, rel=1e-3)
    c = critical_damping(k, m, 0.5)
    assert c == pytest.approx(math.sqrt(k * m))


def test_regularised_coulomb_eq_3_3():
    f1, f2 = coulomb_friction(3.0, 4.0, 1000.0, 0.5, 1e-3)
    assert f1 == pytest.approx(-300.0) and f2 == pytest.approx(-400.0)      # -mu Fn v/|v|
    f1, f2 = coulomb_friction(1e-4, 0.0, 1000.0, 0.5, 1e-3)
    assert f1 == pytest.approx(-50.0) and f2 == 0.0                         # viscous below v_reg


def test_stick_slip_holds_a_pad_on_a_15_deg_slope_without_creep():
    """A 50 kg pad on a 15 deg slope with mu = 0.5 (arctan 0.5 = 26.6 deg) stays put."""
    m, g, slope, dt = 50.0, 1.62, math.radians(15.0), 1e-4
    fn = m * g * math.cos(slope)
    k_t, c_t = 1e6, critical_damping(1e6, m)
    u, v, anchor = 0.0, 0.0, (0.0, 0.0)
    for _ in range(20000):   # 2 s
        f1, _, anchor = stick_slip_friction(u, 0.0, v, 0.0, fn, anchor, 0.5, k_t, c_t)
        v += (m * g * math.sin(slope) + f1) / m * dt
        u += v * dt
    assert abs(u) < 1e-4 and abs(v) < 1e-6 and anchor == (0.0, 0.0)
    # at 30 deg (> arctan mu) the same pad slides with Coulomb friction mu Fn
    slope = math.radians(30.0)
    fn = m * g * math.cos(slope)
    u, v, anchor = 0.0, 0.0, (0.0, 0.0)
    for _ in range(10000):   # 1 s
        f1, _, anchor = stick_slip_friction(u, 0.0, v, 0.0, fn, anchor, 0.5, k_t, c_t)
        v += (m * g * math.sin(slope) + f1) / m * dt
        u += v * dt
    a_expected = g * (math.sin(slope) - 0.5 * math.cos(slope))
    assert v == pytest.approx(a_expected * 1.0, rel=0.02)
    assert f1 == pytest.approx(-0.5 * fn, rel=1e-6)


def test_stick_slip_resets_without_contact():
    f1, f2, anchor = stick_slip_friction(1.0, 2.0, 0.3, 0.0, 0.0, (0.0, 0.0), 0.5, 1e6, 1e3)
    assert (f1, f2) == (0.0, 0.0) and anchor == (1.0, 2.0)


def test_strut_friction_eq_3_8():
    assert MU_PRIMARY_STRUT == 0.35
    assert strut_friction_force(0.5, 1000.0) == pytest.approx(-350.0)
    assert strut_friction_force(-0.5, 1000.0) == pytest.approx(350.0)
    assert strut_friction_force(0.0, 1000.0) == 0.0
    assert strut_friction_force(5e-4, 1000.0) == pytest.approx(-175.0)     # regularised
    # force normal to the strut axis: only the perpendicular part counts
    assert normal_force_on_axis(3.0, 4.0, 0.0, 1.0, 0.0, 0.0) == pytest.approx(4.0)
    a = 1.0 / math.sqrt(2.0)
    assert normal_force_on_axis(1.0, 1.0, 0.0, a, a, 0.0) == pytest.approx(0.0, abs=1e-7)


def test_engine_thrust_eq_3_9():
    p = EngineParams.hovering(750.0, 1.62, delay=0.1, decay_time=0.05)
    assert p.thrust == pytest.approx(1215.0)
    assert engine_thrust(0.3, math.inf, p) == p.thrust          # no contact yet
    assert engine_thrust(0.3, 0.25, p) == p.thrust              # within MECO delay
    assert engine_thrust(0.40, 0.25, p) == pytest.approx(p.thrust * math.exp(-1.0))
    assert engine_thrust(1.0, 0.25, ENGINE_OFF) == 0.0
    # from a spec: off by default; thrust null = the weight
    spec = load_lander_spec(Path(__file__).resolve().parents[2] / "config/landers/rll.yaml")
    off = EngineParams.from_spec(spec.engine, 750.0, 1.62)
    assert not off.enabled and engine_thrust(0.0, math.inf, off) == 0.0
    on = EngineParams.from_spec(spec.engine.model_copy(update={"enabled": True}), 750.0, 1.62)
    assert engine_thrust(0.0, math.inf, on) == pytest.approx(1215.0)
    values = [engine_thrust(0.25 + 0.01 * k, 0.25, p) for k in range(60)]
    assert all(b <= a for a, b in zip(values, values[1:]))
