"""The rigid-body tip-over estimate (landsafe.touchdown.validation.tipping_bound): closed forms and properties."""

from __future__ import annotations

import math

import numpy as np
import pytest

from landsafe.touchdown.validation.tipping_bound import PlanarLander, tipping_speed, tips_over

G_MOON = 1.62
LANDER = PlanarLander(mass=310.85, inertia=108.6, height=0.896, half_base=0.844)  # LEM-4C, 2-2


def test_from_spec_uses_the_footprint_and_com_height(lem4c):
    two_two, one_two_one = PlanarLander.from_spec(lem4c, "2-2"), PlanarLander.from_spec(lem4c, "1-2-1")
    assert two_two.half_base == pytest.approx(one_two_one.half_base * math.cos(math.pi / 4))
    assert two_two.height == pytest.approx(0.896, abs=1e-3) and two_two.mass == pytest.approx(310.85, abs=0.1)
    with pytest.raises(ValueError, match="mode"):
        PlanarLander.from_spec(lem4c, "3-1")


@pytest.mark.parametrize("v_h", np.linspace(0.0, 3.0, 13))
def test_flat_ground_matches_the_closed_form(v_h):
    """Slope 0: one plastic sticking impact at the downhill pad, L = m (h v_h - a v_v) about it."""
    m, i_c, h, a = LANDER.mass, LANDER.inertia, LANDER.height, LANDER.half_base
    v_v = 1.0
    i_pad = i_c + m * (a * a + h * h)
    lever = h * v_h - a * v_v
    expected = lever > 0 and (m * lever) ** 2 / (2 * i_pad) >= m * G_MOON * (math.hypot(a, h) - h)
    assert tips_over(LANDER, 0.0, v_v, v_h, G_MOON) == expected


def test_no_speed_no_tip_on_flat_ground():
    assert not tips_over(LANDER, 0.0, 2.0, 0.0, G_MOON)
    assert not tips_over(LANDER, 0.0, 2.0, 0.0, G_MOON, pivot=True)


def test_beyond_the_static_tipping_angle_it_tips_at_any_speed():
    static = math.atan2(LANDER.half_base, LANDER.height)  # 43.3 deg: the quasi-static 2-2 limit
    assert tipping_speed(LANDER, static + math.radians(2.0), 2.0, G_MOON) == 0.0
    assert tipping_speed(LANDER, static - math.radians(20.0), 2.0, G_MOON) > 0.1


def test_steeper_slopes_tip_at_lower_speed_and_1_2_1_is_stabler():
    speeds = [tipping_speed(LANDER, math.radians(s), 2.0, G_MOON) for s in (10, 15, 20, 25)]
    assert all(a > b for a, b in zip(speeds, speeds[1:]))
    wide = PlanarLander(LANDER.mass, LANDER.inertia, LANDER.height, LANDER.half_base / math.cos(math.pi / 4))
    assert tipping_speed(wide, math.radians(20.0), 2.0, G_MOON) > speeds[2]


def test_earth_gravity_needs_more_speed_than_lunar():
    """The potential barrier scales with g, the impact's angular momentum does not."""
    lunar = tipping_speed(LANDER, math.radians(15.0), 2.0, G_MOON)
    earth = tipping_speed(LANDER, math.radians(15.0), 2.0, 9.81)
    assert earth > lunar
