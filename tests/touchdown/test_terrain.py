"""Terrain height field: plane, features seen through the pad, obstacle, campaign helper."""

from __future__ import annotations

import math

import numpy as np
import pytest

from landsafe.terrain.features import HalfSphereBoulder, PikeCrater
from landsafe.touchdown.terrain import (Obstacle, Terrain, dtm_terrain, feature_terrain, pad_terrain, plane_terrain,
                                       terrain_for)


def test_plane_slope_and_azimuth():
    t = plane_terrain(15.0, downhill_azimuth=math.radians(90.0))
    assert t.height(0.0, 1.0) == pytest.approx(-math.tan(math.radians(15.0)))
    assert t.height(1.0, 0.0) == pytest.approx(0.0)
    n = t.normal(0.3, 0.2)
    assert np.allclose(n, [0.0, math.sin(math.radians(15.0)), math.cos(math.radians(15.0))])
    tp, th, tgx, tgy, _ = t.kernel_data(0.15)
    h, hx, hy = pad_terrain(tp, th, tgx, tgy, 0.4, -1.3, math.inf)
    assert h == pytest.approx(float(t.height(0.4, -1.3)))


def test_boulder_is_dilated_by_the_pad():
    boulder = HalfSphereBoulder(1.0)
    t = feature_terrain(boulder)
    tp, th, tgx, tgy, raw = t.kernel_data(0.15)
    # at the boulder's foot a level pad centred 0.1 m outside already rests on it
    h_out, _, _ = pad_terrain(tp, th, tgx, tgy, 0.6, 0.0, math.inf)
    assert h_out > 0.1
    assert float(boulder.height(0.6, 0.0)) == 0.0
    # top: dilation changes nothing at the crest; raw grid is the feature itself
    h_top, _, _ = pad_terrain(tp, th, tgx, tgy, 0.0, 0.0, math.inf)
    assert h_top == pytest.approx(0.5, abs=2e-3)
    assert raw.max() == pytest.approx(0.5, abs=2e-3)


def test_crater_floor_depth():
    crater = PikeCrater(2.5)
    t = feature_terrain(crater, slope_deg=0.0)
    tp, th, tgx, tgy, _ = t.kernel_data(0.15)
    h, hx, hy = pad_terrain(tp, th, tgx, tgy, 0.0, 0.0, math.inf)
    assert h == pytest.approx(crater.rim_height - crater.depth, abs=1e-6)
    assert abs(hx) < 1e-9 and abs(hy) < 1e-9


def test_dtm_patch_bilinear():
    heights = np.array([[0.0, 1.0], [0.0, 1.0]])
    t = dtm_terrain(heights, 1.0, (0.0, 0.0))
    assert float(t.height(0.25, 0.5)) == pytest.approx(0.25)
    tp, th, tgx, tgy, _ = t.kernel_data(0.1)
    h, hx, _ = pad_terrain(tp, th, tgx, tgy, 0.25, 0.5, math.inf)
    assert h == pytest.approx(0.25) and hx == pytest.approx(1.0)


def _ramp_point(slope, along, above):
    """World (x, z) of a point ``along`` [m] down a ramp of ``slope`` from the origin and
    ``above`` [m] above it, along the ramp normal."""
    return (along * math.cos(slope) + above * math.sin(slope), -along * math.sin(slope) + above * math.cos(slope))


def test_obstacle_block_top_is_finite():
    """The block's top (0.2 m tall, 0.3 m deep) carries a pad over it and ends at its back edge:
    a pad 0.05 m past the face, and 0.05 m short of the back edge, is on the top; one whose rim is
    past the back edge sees the ramp again (the kerb is a box, not a step)."""
    slope = math.radians(20.0)
    t = Terrain(slope=slope, obstacle=Obstacle(distance=2.0, height=0.2, depth=0.3))
    tp, th, tgx, tgy, _ = t.kernel_data(0.15, 0.0, 0.04)
    s_face = 2.0 / math.cos(slope)
    rise = 0.2 / math.cos(slope)
    for along, on_top in ((s_face + 0.05, True), (s_face + 0.25, True), (s_face + 0.3 + 0.16, False)):
        x, z = _ramp_point(slope, along, 0.2 + 0.01)  # the sole 1 cm above the top
        h, _, _ = pad_terrain(tp, th, tgx, tgy, x, 0.0, z - 0.04)
        assert h == pytest.approx(-x * math.tan(slope) + (rise if on_top else 0.0), rel=1e-9), along


def test_obstacle_edge_carries_a_pad_landing_on_it():
    """A pad coming down with its rim over the block's top edge (centre 0.106 m before the face,
    pad radius 0.15 m) rests on the top; at ramp level the same pad is stopped by the face, not
    lifted onto the block; a pad wholly before the face sees the ramp."""
    slope = math.radians(20.0)
    t = Terrain(slope=slope, obstacle=Obstacle(distance=2.0, height=0.2))
    tp, th, tgx, tgy, _ = t.kernel_data(0.15, 0.0, 0.04)
    s_face = 2.0 / math.cos(slope)
    rise = 0.2 / math.cos(slope)
    for along, above, on_top in ((s_face - 0.106, 0.21, True), (s_face - 0.106, 0.01, False),
                                 (s_face - 0.2, 0.21, False)):
        x, z = _ramp_point(slope, along, above + 0.04)
        h, _, _ = pad_terrain(tp, th, tgx, tgy, x, 0.0, z - 0.04)
        assert h == pytest.approx(-x * math.tan(slope) + (rise if on_top else 0.0), rel=1e-9), (along, above)


def test_obstacle_top_takes_the_pad_itself_not_its_vertical_projection():
    """Issue 21: on a 20 deg ramp a pad joint 0.19 m above it (sole 0.15 m) sits 0.19 tan 20 deg
    = 69 mm uphill of the ramp point straight below it. With its rim 30 mm short of the face,
    that point's rim is 39 mm past the face: the pad must see the ramp (it comes down beside
    the face), not the top."""
    slope = math.radians(20.0)
    t = Terrain(slope=slope, obstacle=Obstacle(distance=2.0, height=0.2))
    tp, th, tgx, tgy, _ = t.kernel_data(0.15, 0.0, 0.04)
    s_face = 2.0 / math.cos(slope)
    x, z = _ramp_point(slope, s_face - 0.15 - 0.03, 0.15 + 0.04)
    below = x / math.cos(slope) + 0.15 - s_face  # rim of the pad's vertical projection past the face
    assert 0.035 < below < 0.045
    h, _, _ = pad_terrain(tp, th, tgx, tgy, x, 0.0, z - 0.04)
    assert h == pytest.approx(-x * math.tan(slope), rel=1e-9)


def test_obstacle_height_field_is_finite():
    """``Terrain.height`` (clearance, drawing) has the block's top over its depth only."""
    slope = math.radians(20.0)
    t = Terrain(slope=slope, obstacle=Obstacle(distance=2.0, height=0.2, depth=0.3))
    xs = np.array([1.9, 2.1, 2.0 + 0.3 * math.cos(slope) + 0.05])
    np.testing.assert_allclose(t.height(xs, 0.0) + xs * math.tan(slope), [0.0, 0.2 / math.cos(slope), 0.0])
    with pytest.raises(ValueError, match="depth"):
        Obstacle(distance=2.0, height=0.2, depth=0.0)


def test_terrain_for_codes_and_errors():
    assert terrain_for(5.0, "F").features == ()
    assert isinstance(terrain_for(5.0, "B", 1.0).features[0], HalfSphereBoulder)
    assert isinstance(terrain_for(5.0, "C", 2.5).features[0], PikeCrater)
    assert terrain_for(5.0, "C", 2.5) is terrain_for(5.0, "C", 2.5)  # cached for campaigns
    with pytest.raises(ValueError, match="feature_kind"):
        terrain_for(5.0, "X", 1.0)
    with pytest.raises(ValueError, match="feature_size_m"):
        terrain_for(5.0, "B", 0.0)
    with pytest.raises(ValueError, match="slope"):
        plane_terrain(75.0)
