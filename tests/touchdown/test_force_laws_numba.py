"""The pure force laws compile unchanged with numba and give the interpreter's numbers.

The simulation loop numba-compiles them (landsafe.touchdown.kernel); this guards the laws'
numba compatibility at the source.
"""

from __future__ import annotations

import types

import numba
import pytest

from landsafe.touchdown import bendix_soil, bending_rod, footpad_contact, honeycomb, strut_friction
from landsafe.touchdown.soils import LUNAR_REGOLITH, QUARTZ_SAND_WF34


def _jit(func, helpers=()):
    glb = dict(func.__globals__)
    for name in helpers:
        h = glb[name]
        glb[name] = numba.njit(types.FunctionType(h.__code__, glb, name, h.__defaults__))
    return numba.njit(types.FunctionType(func.__code__, glb, func.__name__, func.__defaults__))


def _same(a, b):
    if isinstance(a, tuple):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            _same(x, y)
    else:
        assert a == pytest.approx(b, rel=1e-12, abs=1e-12)


def test_laws_compile_with_numba_and_agree():
    hp = honeycomb.HoneycombParams(1.91e6, (3700.0, 6900.0, 10900.0), (0.077, 0.077, 0.077))
    hc = _jit(honeycomb.honeycomb_force)
    for s, p in [(0.001, 0.0), (0.1, 0.0), (0.2, 0.09), (0.3, 0.231), (-0.1, 0.05)]:
        _same(hc(s, p, hp), honeycomb.honeycomb_force(s, p, hp))
    bp = bending_rod.BendingRodParams(350e3, 920.0, 42.0, 2000.0, 2800.0, -0.61)
    br = _jit(bending_rod.bending_rod_force)
    for s, st in [(0.001, (0.0, 0.0)), (0.02, (0.0, 0.0)), (-0.05, (0.01, 0.0)), (0.0, (0.01, 0.02))]:
        st = bending_rod.BendingRodState(*st)
        _same(br(s, st, bp), bending_rod.bending_rod_force(s, st, bp))
    stick = _jit(footpad_contact.stick_slip_friction)
    for args in [(0.01, 0.0, 0.1, 0.0, 1000.0, (0.0, 0.0), 0.5, 1e6, 1e3),
                 (1e-4, 2e-4, 0.0, 0.0, 1000.0, (0.0, 0.0), 0.5, 1e6, 1e3)]:
        _same(stick(*args), footpad_contact.stick_slip_friction(*args))
    fric = _jit(strut_friction.strut_friction_force)
    _same(fric(0.3, 500.0, 0.35, 1e-3), strut_friction.strut_friction_force(0.3, 500.0, 0.35, 1e-3))
    soil = _jit(bendix_soil.bendix_soil_force,
                ("relative_density", "strength_coefficient", "drag_coefficient", "strength_rate",
                 "drag_factor", "bearing_capacity", "drag_force"))
    for material, g in ((QUARTZ_SAND_WF34, 9.81), (LUNAR_REGOLITH, 1.62)):
        sp = bendix_soil.SoilContactParams.build(material, 0.15, g, damping=100.0)
        st_py = st_nb = bendix_soil.SOIL_VIRGIN
        for s, v in [(0.01, 1.0), (0.1, 1.0), (0.0999, -0.5), (0.05, -0.5), (0.12, 1.0)]:
            out_nb, out_py = soil(s, v, st_nb, sp), bendix_soil.bendix_soil_force(s, v, st_py, sp)
            _same(out_nb, out_py)
            st_nb, st_py = out_nb[1], out_py[1]
