"""Analytic mass properties vs Annex A2, Table 5-1 (LEM-4C) and Table 8-1 (RLL)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from landsafe.lander import leg_points, load_lander_spec, mass_properties
from landsafe.lander.mass_properties import cuboid_inertia, tube_inertia

LANDERS = Path(__file__).resolve().parents[2] / "config" / "landers"


@pytest.mark.parametrize("mass, ra, ri, length, ixx, iyy", [
    (141.00, 0.600, 0.550, 0.580, 46.7063, 27.3058),   # LEM platform
    (10.77, 0.040, 0.035, 0.840, 0.0152, 0.6409),      # LEM leg (upper tube)
    (9.67, 0.034, 0.025, 0.830, 0.0086, 0.5594),       # LEM primary strut
    (2.70, 0.150, 0.0, 0.040, 0.0304, 0.0155),         # LEM footpad
    (20.80, 0.093, 0.068, 0.320, 0.1364, 0.2457),      # LEM centre mass
    (604.0, 1.280, 0.0, 1.658, 494.0, 385.0),          # RLL platform
    (4.60, 0.043, 0.035, 2.030, 0.0070, 1.5832),       # RLL leg
])
def test_primitives_reproduce_annex_a2_inertias(mass, ra, ri, length, ixx, iyy):
    axial, transverse = tube_inertia(mass, ra, ri, length)
    assert axial == pytest.approx(ixx, rel=0.02, abs=2e-4)
    assert transverse == pytest.approx(iyy, rel=0.02, abs=2e-4)


def test_cuboid_reproduces_annex_a2_gripper_flange():
    i = np.diag(cuboid_inertia(7.69, 0.05, 0.10, 0.215))
    assert i == pytest.approx([0.0360, 0.0312, 0.0080], abs=2e-4)


def test_lem4c_matches_table_5_1_numerical_column_within_5_percent():
    spec = load_lander_spec(LANDERS / "lem4c.yaml")
    mp = mass_properties(spec)
    ref = spec.reference
    assert mp.mass == pytest.approx(ref.mass, rel=0.05)
    assert mp.mass == pytest.approx(310.9, abs=0.1)
    assert np.diag(mp.inertia) == pytest.approx(ref.inertia, rel=0.05)
    assert mp.com[0] == pytest.approx(0.118, rel=0.05)            # x_COM above the baseplate
    assert mp.ground_clearance == pytest.approx(0.778, rel=0.05)
    assert mp.footprint_diameter == pytest.approx(2.388, rel=0.05)
    assert mp.com_height == pytest.approx(0.118 + 0.778, rel=0.05)
    # Table 4-1 (physical): Ixx = 141.4 +17.3/-0.0 measured
    assert 141.4 <= mp.inertia[0, 0] <= 141.4 + 17.3
    # COM on the axis, principal axes = body axes, Iyy = Izz (symmetric legs)
    assert np.allclose(mp.com[1:], 0.0, atol=1e-12)
    assert np.allclose(mp.inertia - np.diag(np.diag(mp.inertia)), 0.0, atol=1e-9)
    assert mp.inertia[1, 1] == pytest.approx(mp.inertia[2, 2], rel=1e-3)


def test_rll_matches_table_8_1():
    spec = load_lander_spec(LANDERS / "rll.yaml")
    mp = mass_properties(spec)
    assert mp.mass == pytest.approx(750.0, abs=0.01)
    assert mp.footprint_diameter == pytest.approx(5.6, rel=1e-9)
    assert mp.com_height == pytest.approx(1.82, rel=0.01)
    assert mp.ground_clearance == pytest.approx(0.63, rel=1e-9)
    assert np.diag(mp.inertia)[1:] == pytest.approx([1000.0, 1000.0], rel=0.05)
    # Ixx ~700 within 5 % although the load-limiter rule moves the legs out (rll.yaml header)
    assert mp.inertia[0, 0] == pytest.approx(700.0, rel=0.05)
    assert mp.com_height == pytest.approx(0.65 * 2.8, rel=0.01)   # h_COM ~ 0.65 r_FP


def test_rll_bodies_stay_within_5_percent_of_annex_a2():
    # The platform is narrowed for I_xx (rll.yaml header); it must stay an Annex A2 platform.
    spec = load_lander_spec(LANDERS / "rll.yaml")
    platform = next(b for b in spec.platform if b.name == "platform")
    assert (platform.mass, platform.length) == (604.0, 1.658)
    assert platform.outer_radius == pytest.approx(1.280, rel=0.05)
    axial, transverse = tube_inertia(platform.mass, platform.outer_radius, platform.inner_radius, platform.length)
    assert axial == pytest.approx(494.0, rel=0.05)
    assert transverse == pytest.approx(385.0, rel=0.05)
    leg = spec.leg
    assert (leg.upper_tube.length, leg.lower_tube.length, leg.secondary_tube.length) == (2.030, 1.070, 1.240)
    assert (leg.upper_tube.mass, leg.lower_tube.mass, leg.secondary_tube.mass, leg.footpad.mass) == (
        4.60, 4.10, 0.65, 1.50)


def test_legs_are_rotationally_symmetric():
    spec = load_lander_spec(LANDERS / "lem3c.yaml")
    legs = leg_points(spec)
    for k, leg in enumerate(legs):
        theta = 2.0 * math.pi * k / 3
        assert leg.azimuth == pytest.approx(theta)
        x, y, z = leg.footpad_joint
        assert (y, z) == pytest.approx((1.194 * math.cos(theta), 1.194 * math.sin(theta)))
    mp = mass_properties(spec)
    assert mp.mass == pytest.approx(310.85 - 26.14, abs=1e-3)   # ballast 3 x 12.2667 kg
    assert mp.inertia[1, 1] == pytest.approx(mp.inertia[2, 2], rel=1e-3)


def test_inverted_tripod_junction_is_on_the_lower_tube():
    it = load_lander_spec(LANDERS / "lem4it.yaml")
    c = load_lander_spec(LANDERS / "lem4c.yaml")
    leg_it, leg_c = leg_points(it)[0], leg_points(c)[0]
    dist_to_pad = math.dist(leg_it.junction, leg_it.footpad_joint)
    assert dist_to_pad == pytest.approx(0.15)
    assert dist_to_pad < it.leg.lower_tube.length                       # on the lower tube
    assert math.dist(leg_c.junction, leg_c.primary_attachment) < c.leg.upper_tube.length
    assert mass_properties(it).mass > mass_properties(c).mass            # longer struts
