"""Granular-soil footpad contact (thesis 3.3.2.3, eq. 3.4-3.7, Table 3-4, Annex A3)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from landsafe.touchdown.bendix_soil import (SOIL_VIRGIN, SoilContactParams, bearing_capacity,
                                            bearing_capacity_coefficients, bendix_soil_force,
                                            drag_coefficient, drag_force, relative_density,
                                            strength_coefficient, strength_rate)
from landsafe.touchdown.soils import (GRAVITY, LUNAR_REGOLITH, QUARTZ_SAND_WF34, SOILS, Soil,
                                      soil_for)

WF34 = SoilContactParams.build(QUARTZ_SAND_WF34, 0.15, GRAVITY["E"])


def test_codes_and_gravity():
    assert GRAVITY == {"L": 1.62, "E": 9.81}
    assert soil_for("R", "L") is None
    assert soil_for("S", "L") is LUNAR_REGOLITH and SOILS["S"]["E"] is QUARTZ_SAND_WF34
    with pytest.raises(ValueError, match="'X'"):
        soil_for("X", "L")
    with pytest.raises(ValueError, match="'M'"):
        soil_for("S", "M")


def test_annex_a3_descriptors():
    assert math.degrees(QUARTZ_SAND_WF34.friction_angle) == pytest.approx(32.0)
    assert QUARTZ_SAND_WF34.cohesion == 60.0 and QUARTZ_SAND_WF34.density == 1400.0
    assert math.degrees(LUNAR_REGOLITH.friction_angle) == pytest.approx(42.0)
    assert LUNAR_REGOLITH.cohesion == 500.0 and LUNAR_REGOLITH.density == 1500.0


def test_bearing_capacity_factors_match_the_textbook_values():
    """Phi* = 30 deg: N_q = 18.40, N_c = 30.14 (Prandtl/Reissner), N_gamma = 2 (N_q - 1) tan Phi*."""
    phi = math.atan(1.5 * math.tan(math.radians(30.0)))   # so that Phi* = 30 deg
    soil = Soil("test", phi, 300.0, 1000.0, 0.3, 0.3, 1.0, 1e7, 0.3, "test")
    c_nc, c_ngamma, c_nq = bearing_capacity_coefficients(soil, 0.3, 10.0)
    n_q = c_nq / (1.20 * 1000.0 * 10.0)
    n_c = c_nc / (1.25 * 200.0)
    n_gamma = c_ngamma / (0.60 * 1000.0 * 10.0 * 0.3 / 2.0)
    assert n_q == pytest.approx(18.40, abs=0.01)
    assert n_c == pytest.approx(30.14, abs=0.01)
    assert n_gamma == pytest.approx(2.0 * 17.40 * math.tan(math.radians(30.0)), rel=1e-3)


def test_bendix_coefficients():
    tan32 = math.tan(math.radians(32.0))
    assert strength_coefficient(0.22, tan32) == pytest.approx(29 * (3 + 9.25 * 0.22) * tan32 ** 1.55)
    # C_D branches meet the Annex A3 formulas on either side of D_r = 0.5
    assert drag_coefficient(0.22, tan32, 1.0) == pytest.approx(0.8 + (4 + 80 * 0.22) * tan32)
    assert drag_coefficient(0.7, tan32, 1.0) == pytest.approx(0.8 + 4 * tan32 * math.exp(4.83 * 0.7))


def test_relative_density_varies_linearly_with_depth():
    assert relative_density(0.0, WF34) == pytest.approx(0.22)
    assert relative_density(0.2, WF34) == pytest.approx(0.46)
    assert relative_density(0.4, WF34) == pytest.approx(0.70)
    assert relative_density(1.0, WF34) == pytest.approx(0.70)
    assert strength_rate(0.3, WF34) > strength_rate(0.1, WF34) > strength_rate(0.0, WF34)
    lunar = SoilContactParams.build(LUNAR_REGOLITH, 0.15, GRAVITY["L"])
    assert relative_density(0.25, lunar) == pytest.approx(0.75)


def _drive(depths, params, state=SOIL_VIRGIN, dt=1e-4):
    out = []
    prev = depths[0]
    for s in depths:
        fn, state = bendix_soil_force(s, (s - prev) / dt, state, params)
        out.append((fn, state))
        prev = s
    return out, state


def test_branch_switching_shallow_then_deep():
    """Table 3-4: 1 (load) -> 2 (rebound) -> 3 (separated, plastic set) -> 1 -> 4 (elastic)."""
    # shallow loading to 5 mm: F_ms = ~350 N < F_bc = ~640 N -> elastic rebound, not branch 4
    load = np.linspace(0.0, 0.005, 51)
    out, st = _drive(load, WF34)
    assert st.branch == 1
    f_peak = st.force_ms
    assert f_peak == pytest.approx(quad(lambda z: strength_rate(z, WF34), 0, 0.005)[0], rel=1e-4)
    assert f_peak < bearing_capacity(0.005, WF34)
    out, st = _drive(np.linspace(0.005, 0.00499, 3), WF34, st)
    assert st.branch == 2 and st.force_ms == pytest.approx(f_peak - WF34.k_s * 1e-5, rel=1e-6)
    out, st = _drive(np.linspace(0.00499, 0.002, 30), WF34, st)
    assert st.branch == 3 and st.force_ms == 0.0
    assert st.surface == pytest.approx(0.005 - f_peak / WF34.k_s)   # plastic set
    # going down again: no force until the pad reaches the stored surface
    fn, st = bendix_soil_force(st.surface - 1e-5, 0.1, st, WF34)
    assert fn == 0.0 and st.branch == 3
    # deep loading to 80 mm: F_ms >> F_bc -> at the reversal the law becomes full-elastic
    out, st = _drive(np.linspace(st.depth, 0.08, 800), WF34, st)
    assert st.branch == 1
    f_peak = st.force_ms
    assert f_peak > bearing_capacity(0.08, WF34)
    out, st = _drive(np.array([0.08, 0.0799]), WF34, st)
    assert st.branch == 4
    assert st.force_ms == pytest.approx(f_peak - WF34.k_s * 1e-4, rel=1e-6)
    # full-elastic: reloading returns on k_s to the same force (no further plastic strain)
    out, st = _drive(np.array([0.0799, 0.08]), WF34, st)
    assert st.branch == 4 and st.force_ms == pytest.approx(f_peak, rel=1e-9)
    out, st = _drive(np.array([0.08, 0.0]), WF34, st)
    assert st.branch == 4 and out[-1][0] == 0.0


def test_drag_only_while_penetrating():
    assert drag_force(0.05, 2.0, WF34) > 0.0
    assert drag_force(0.05, -2.0, WF34) == 0.0
    fn, st = bendix_soil_force(1e-3, 3.0, SOIL_VIRGIN, WF34)
    assert fn == pytest.approx(st.force_ms + drag_force(1e-3, 3.0, WF34))


def _drop(damping=0.0, t_end=0.4, dt=1.0e-5, mass=200.0, v0=3.0):
    """1-DOF footpad drop of 3.3.2.3: 200 kg on a 300 mm pad at 3 m/s into Wf34, Earth g."""
    g = GRAVITY["E"]
    p = SoilContactParams.build(QUARTZ_SAND_WF34, 0.15, g, damping=damping)
    s, v, st = 0.0, v0, SOIL_VIRGIN
    rows = []
    for i in range(int(round(t_end / dt))):
        fn, st = bendix_soil_force(s, v, st, p)
        fdd = fn - st.force_ms if st.branch == 1 else 0.0
        rows.append((i * dt, s, v, fn, st.force_ms, fdd, st.branch, st.surface))
        v += (g - fn / mass) * dt   # symplectic Euler: s is advanced with the new v
        s += v * dt
    return p, np.array(rows)


def test_soil_drop_closes_energy_balance_and_switches_to_branch_4():
    mass, g, v0 = 200.0, GRAVITY["E"], 3.0
    p, h = _drop()
    t, s, v, fn, fms, fdd, branch = (h[:, k] for k in range(7))
    i_sw = int(np.argmax(branch == 4))
    assert i_sw > 0 and np.all(branch[1:i_sw] == 1) and np.all(branch[i_sw:] == 4)
    s_sw, f_sw = s[i_sw - 1], fms[i_sw - 1]
    # switch at the end of the first penetration, once F_ms exceeds the bearing capacity
    assert v[i_sw] <= 0.0 < v[i_sw - 2]
    assert f_sw > bearing_capacity(s_sw, p) and f_sw > mass * g
    assert 0.05 < t[i_sw] < 0.15            # Fig. 3-7: switch at t ~ 0.1 s
    # the force peak at impact is dominated by the displacement drag (Fig. 3-8)
    k_peak = int(np.argmax(fn))
    assert fdd[k_peak] > fms[k_peak]
    # energy: drag work + plastic work of F_ms (analytic virgin curve) + elastic energy
    w_dd = np.concatenate([[0.0], np.cumsum(0.5 * (fdd[1:] + fdd[:-1]) * np.diff(s))])
    f_virgin = lambda z: quad(lambda y: strength_rate(y, p), 0.0, z)[0]
    w_ms_loading = quad(f_virgin, 0.0, s_sw, limit=200)[0]
    w_plastic = w_ms_loading - f_sw ** 2 / (2.0 * p.k_s)
    e0 = 0.5 * mass * v0 ** 2
    after = slice(i_sw, None)
    e = (0.5 * mass * v[after] ** 2 - mass * g * s[after] + w_dd[after] + w_plastic
         + fms[after] ** 2 / (2.0 * p.k_s))
    assert np.max(np.abs(e - e0)) < 0.01 * e0
    assert 0.05 < s.max() < 0.2


def test_soil_drop_with_damping_comes_to_rest_on_its_weight():
    mass, g = 200.0, GRAVITY["E"]
    p0 = SoilContactParams.build(QUARTZ_SAND_WF34, 0.15, g)
    c = 0.2 * 2.0 * math.sqrt(p0.k_s * mass)
    _, h = _drop(damping=c, t_end=0.3)
    assert h[-1, 6] == 4
    assert h[-1, 3] == pytest.approx(mass * g, rel=0.01)
    assert abs(h[-1, 2]) < 1e-3
