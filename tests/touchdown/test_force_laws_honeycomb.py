"""Staged honeycomb primary strut (thesis 3.3.2.1, Table 3-2)."""

from __future__ import annotations

import numpy as np
import pytest

from landsafe.touchdown.honeycomb import HoneycombParams, honeycomb_force

LEM = HoneycombParams(1.91e6, (3700.0, 6900.0, 10900.0), (0.077, 0.077, 0.077))


def _work(strokes, params=LEM, plastic=0.0):
    """Trapezoidal work of the strut force along a stroke path [J], final force and crush."""
    f_old, plastic = honeycomb_force(strokes[0], plastic, params)
    work, s_old = 0.0, strokes[0]
    for s in strokes[1:]:
        f, plastic = honeycomb_force(s, plastic, params)
        work += 0.5 * (f + f_old) * (s - s_old)
        f_old, s_old = f, s
    return work, f_old, plastic


def test_elastic_below_first_crush_level():
    f, plastic = honeycomb_force(1.0e-3, 0.0, LEM)
    assert f == pytest.approx(1.91e3)
    assert plastic == 0.0


def test_compression_only():
    # after crushing 50 mm, extending the strut beyond the crushed length carries no force
    _, _, plastic = _work(np.linspace(0.0, 0.05, 501))
    for s in (plastic - 1e-4, 0.0, -0.1):
        f, p = honeycomb_force(s, plastic, LEM)
        assert f == 0.0 and p == plastic


@pytest.mark.parametrize("stage, table_energy", [(0, 285.0), (1, 530.0), (2, 840.0)])
def test_stage_energy_matches_table_3_2(stage, table_energy):
    """Quasi-static crush energy of each stage = F_lim x stroke, within 2 % of Table 3-2."""
    k = LEM.k
    start = sum(LEM.stroke[:stage])
    # crush front at the stage start: load elastically, crush the whole stage, unload
    s_end = start + LEM.stroke[stage] + LEM.f_lim[stage] / k
    path = np.concatenate([np.linspace(start, s_end, 2001), np.linspace(s_end, start, 200)])
    assert honeycomb_force(start + 0.5 * LEM.f_lim[stage] / k, start, LEM)[0] == pytest.approx(
        0.5 * LEM.f_lim[stage])  # this stage (not the previous one) takes the load
    work, f_end, plastic = _work(path, plastic=start)
    assert plastic == pytest.approx(start + LEM.stroke[stage])
    assert f_end == 0.0
    assert work == pytest.approx(table_energy, rel=0.02)
    assert work == pytest.approx(LEM.stage_energy(stage), rel=2e-4)  # trapezoid at the kinks


def test_full_crush_energy_and_bottoming():
    """Crushing all stages dissipates sum F_lim,j s_j (+ elastic ramps, returned on unloading)."""
    total = LEM.total_stroke
    s_max = total + LEM.f_lim[-1] / LEM.k
    path = np.concatenate([np.linspace(0.0, s_max, 20001), np.linspace(s_max, 0.0, 2001)])
    work, f_end, plastic = _work(path)
    assert plastic == pytest.approx(total)
    assert f_end == 0.0
    assert work == pytest.approx(sum(LEM.stage_energy(j) for j in range(3)), rel=2e-3)
    # bottomed out: no further crush, elastic end stop on k
    f, p = honeycomb_force(total + 0.01, total, LEM)
    assert p == total and f == pytest.approx(LEM.k * 0.01)


def test_cycle_dissipation_equals_hysteresis_area():
    """Load to 100 mm, unload, reload to 120 mm: the net work equals the analytic loop area."""
    s1, s2 = 0.100, 0.120
    path = np.concatenate([np.linspace(0, s1, 4001), np.linspace(s1, 0, 4001), np.linspace(0, s2, 4001),
                           np.linspace(s2, 0, 4001)])
    work, f_end, plastic = _work(path)
    # dissipated = integral of F_lim over the crush path (exact: piecewise constant)
    crush = plastic
    expected = 3700.0 * min(crush, 0.077) + 6900.0 * max(0.0, min(crush, 0.154) - 0.077)
    assert f_end == 0.0
    assert work == pytest.approx(expected, rel=2e-3)


def test_monotone_force_on_monotone_loading():
    plastic, last = 0.0, 0.0
    for s in np.linspace(0.0, 0.3, 3001):
        f, plastic = honeycomb_force(s, plastic, LEM)
        assert f >= last - 1e-9
        last = f
    assert last > LEM.f_lim[-1]  # past the crush budget: end stop


def test_rebound_is_elastic():
    f_peak, plastic = honeycomb_force(0.05, 0.0, LEM)
    assert f_peak == pytest.approx(3700.0)
    f, p = honeycomb_force(0.05 - 1.0e-3, plastic, LEM)
    assert p == plastic and f == pytest.approx(3700.0 - LEM.k * 1.0e-3)


def test_rll_single_stage_energy():
    rll = HoneycombParams(3.87e6, (7500.0,), (0.28,))
    assert rll.stage_energy(0) == pytest.approx(2100.0, rel=0.01)  # Table 8-2: 2.10 kJ
    s_end = 0.28 + 7500.0 / 3.87e6
    work, _, plastic = _work(np.concatenate([np.linspace(0, s_end, 5001), np.linspace(s_end, 0, 501)]), params=rll)
    assert plastic == pytest.approx(0.28)
    assert work == pytest.approx(2100.0, rel=0.01)
