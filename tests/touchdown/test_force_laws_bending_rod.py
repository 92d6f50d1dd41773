"""Bending-rod secondary strut (thesis 3.3.2.2, Table 3-3; RLL Table 8-2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from landsafe.touchdown.bending_rod import BENDING_ROD_VIRGIN, BendingRodParams, bending_rod_force

LEM = BendingRodParams(350.0e3, 920.0, 42.0, 2000.0, 2800.0, -0.61)
RLL = BendingRodParams(1.0e6, 1000.0, 35.0, 2500.0, 3500.0, -0.6)


def _walk(path, params, state=BENDING_ROD_VIRGIN):
    """Trapezoidal work done ON the rod along an extension path [J], final force and state."""
    f_old, state = bending_rod_force(path[0], state, params)
    work = 0.0
    for s_old, s in zip(path[:-1], path[1:]):
        f, state = bending_rod_force(s, state, params)
        work += 0.5 * (f + f_old) * (s - s_old)
        f_old = f
    return work, f_old, state


def _plastic_work(params, state):
    """Analytic dissipation: integral of the yield laws over the plastic strokes [J]."""
    p_t, p_c = state
    a, b, c = params.tension_a, params.tension_b, params.tension_c
    w_t = a / b * (math.exp(b * p_t) - 1.0) + c * p_t
    a, b = params.compression_a, params.compression_b
    w_c = a / b * (math.exp(b * p_c) - 1.0)
    return w_t + w_c


def test_elastic_below_yield_both_ways():
    f, st = bending_rod_force(5.0e-3, BENDING_ROD_VIRGIN, LEM)
    assert f == pytest.approx(1750.0) and st == BENDING_ROD_VIRGIN
    f, st = bending_rod_force(-5.0e-3, BENDING_ROD_VIRGIN, LEM)
    assert f == pytest.approx(-1750.0) and st == BENDING_ROD_VIRGIN


def test_yield_levels_of_table_3_3():
    # tension yields at 0.92 + 2 = 2.92 kN, compression at 2.8 kN
    f, st = bending_rod_force(0.012, BENDING_ROD_VIRGIN, LEM)
    assert f == pytest.approx(LEM.yield_tension(st.plastic_tension), abs=1e-3)
    assert 2920.0 < f < 2920.0 * math.exp(42.0 * 0.004)
    f, st = bending_rod_force(-0.012, BENDING_ROD_VIRGIN, LEM)
    assert -f == pytest.approx(LEM.yield_compression(st.plastic_compression), abs=1e-3)
    # softening law: slightly more plastic stroke than with a constant 2.8 kN
    assert st.plastic_compression == pytest.approx(0.012 - 2800.0 / 350e3, rel=1e-2)


@pytest.mark.parametrize("params, stroke, table, sign", [
    (LEM, 0.030, 85.0, 1.0),      # Table 3-3 tension ~85 J over 30 mm
    (LEM, 0.070, 180.0, -1.0),    # Table 3-3 compression ~180 J over 70 mm
    (RLL, 0.050, 240.0, 1.0),     # Table 8-2 0.24 kJ over 50 mm
    (RLL, 0.140, 490.0, -1.0),    # Table 8-2 0.49 kJ over 140 mm
])
def test_quasi_static_energy_within_10_percent(params, stroke, table, sign):
    work, _, _ = _walk(sign * np.linspace(0.0, stroke, 4001), params)
    assert work == pytest.approx(table, rel=0.10)


def test_tension_compression_cycle_dissipates_the_hysteresis_area():
    """Closed cycle (zero force at both ends): net work = plastic work of the yield laws."""
    path = np.concatenate([np.linspace(0.0, 0.030, 3001), np.linspace(0.030, -0.070, 10001),
                           np.linspace(-0.070, 0.0, 7001)])
    work, _, state = _walk(path, LEM)
    # unload to zero force from the final (compressive) state
    s_zero = state.plastic_tension - state.plastic_compression
    tail, f0, state2 = _walk(np.linspace(path[-1], s_zero, 201), LEM, state)
    assert state2 == state and abs(f0) < 1e-6
    assert state.plastic_tension > 0.015 and state.plastic_compression > 0.05
    assert work + tail == pytest.approx(_plastic_work(LEM, state), rel=2e-3)


def test_monotone_loading_gives_monotone_force():
    state, last = BENDING_ROD_VIRGIN, 0.0
    for s in np.linspace(0.0, 0.05, 2001):
        f, state = bending_rod_force(s, state, LEM)
        assert f >= last - 1e-9
        last = f
    state = BENDING_ROD_VIRGIN
    for s in np.linspace(0.0, -0.10, 2001):
        f, state = bending_rod_force(s, state, LEM)
        # softening compression law: |F| may decrease only along the plastic curve
        assert f <= 0.0
        if state.plastic_compression > 0.0:
            assert -f == pytest.approx(LEM.yield_compression(state.plastic_compression), abs=1e-3)


def test_unloading_is_elastic_and_keeps_the_permanent_set():
    f_peak, state = bending_rod_force(0.025, BENDING_ROD_VIRGIN, LEM)
    f, st = bending_rod_force(0.025 - 1.0e-3, state, LEM)
    assert st == state
    assert f == pytest.approx(f_peak - 350.0, rel=1e-6)  # k_ss x 1 mm
    f0, _ = bending_rod_force(state.plastic_tension, state, LEM)
    assert f0 == pytest.approx(0.0, abs=1e-9)
