"""Stability distance (eq. 3.10) and ground clearance (eq. 3.11) against exact geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from landsafe.lander import mass_properties
from landsafe.touchdown.ground_clearance import clearance_radius, footprint_offsets, ground_clearance_kernel
from landsafe.touchdown.plant import build_model
from landsafe.touchdown.stability_distance import stability_distance
from landsafe.touchdown.terrain import feature_terrain, plane_terrain
from landsafe.terrain.features import HalfSphereBoulder


def _rot(axis, angle):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def _lander_on_ground(spec):
    """Pad centres and COM (plant frame shifted so the pad soles are at z = 0)."""
    model = build_model(spec)
    mp = mass_properties(spec)
    com = np.array([mp.com[1], mp.com[2], mp.com[0]])  # body (x up) -> plant (z up)
    shift = np.array([0.0, 0.0, -spec.ground_height])
    return model.foot_nominal + shift, com + shift


def test_level_lander_geometric_value(any_lander):
    pads, com = _lander_on_ground(any_lander)
    r = any_lander.footprint_diameter / 2
    n = any_lander.n_legs
    offset = math.hypot(com[0], com[1])
    assert stability_distance(com, pads) == pytest.approx(r * math.cos(math.pi / n), abs=offset + 1e-12)


def _crossing_angle(pads, com, pivot, axis):
    """Tilt angle (about ``axis`` through ``pivot``) at which d_stab crosses 0 (bisection)."""
    def d(angle):
        rot = _rot(axis, angle)
        return stability_distance(pivot + (com - pivot) @ rot.T, pivot + (pads - pivot) @ rot.T)
    lo, hi = 0.0, math.radians(89.0)
    assert d(lo) > 0 > d(hi)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if d(mid) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


def test_quasi_static_tilt_2_2_and_1_2_1(lem4c):
    pads, com = _lander_on_ground(lem4c)
    r = lem4c.footprint_diameter / 2
    h = com[2] - pads[0, 2] + lem4c.leg.footpad.thickness  # COM above the soles (= pad plane + pad)
    h = com[2]  # soles at z = 0; pad centres are the joints, tilt about the sole line
    # 2-2: tip over the edge through pads 1 and 2 (the pads' sole line)
    soles = pads - np.array([0.0, 0.0, lem4c.leg.footpad.thickness])
    edge = soles[1] - soles[0]
    a22 = _crossing_angle(soles, com, soles[0], edge)
    assert a22 == pytest.approx(math.atan(r * math.cos(math.pi / 4) / h), abs=1e-6)
    # 1-2-1: tip over pad 1 about the horizontal axis normal to its radius
    a121 = _crossing_angle(soles, com, soles[0], [0.0, -1.0, 0.0])
    assert a121 == pytest.approx(math.atan(r / h), abs=1e-6)
    assert math.degrees(a121) == pytest.approx(52.5, abs=1.5)  # Table 5-6 note 1


def test_ground_clearance_plane_and_boulder(lem4c):
    model = build_model(lem4c)
    for slope in (0.0, 15.0):
        t = plane_terrain(slope)
        tp, _, _, _, raw = t.kernel_data(0.15)
        rot = _rot([0.0, 1.0, 0.0], math.radians(slope))  # lander aligned with the slope
        lift = np.array([0.0, 0.0, -lem4c.ground_height / math.cos(math.radians(slope))])
        belly = model.belly_points @ rot.T + lift
        pads = model.foot_nominal @ rot.T + lift
        d = ground_clearance_kernel(belly, pads, tp, raw, footprint_offsets())
        assert d == pytest.approx(lem4c.ground_clearance, abs=1e-9)
    boulder = HalfSphereBoulder(0.5, center=(0.8, 0.0))  # inside the footprint, not under the belly
    tp, _, _, _, raw = feature_terrain(boulder).kernel_data(0.15, clearance_radius(1.194))
    lift = np.array([0.0, 0.0, -lem4c.ground_height])
    d = ground_clearance_kernel(model.belly_points + lift, model.foot_nominal + lift, tp, raw, footprint_offsets())
    assert d == pytest.approx(lem4c.ground_clearance - 0.25, abs=3e-3)
