"""The named slots of the kernel's arrays (``landsafe.touchdown.slots``) tile their arrays and hold
what they name."""

from __future__ import annotations

import math

import numpy as np
import pytest

from landsafe.touchdown import slots
from landsafe.touchdown.terrain import Obstacle, Terrain

WIDTH = {"G_COM_PLATFORM": 3, "G_I_PLATFORM": 9, "TP_WALL_NORMAL": 3, "TP_WALL_POINT": 3, "TP_RAMP_NORMAL": 3,
         "O_ACC_VEC": 3, "O_COM": 3, "LO_EXT": 2, "LO_F_SEC": 2, "LO_PAD": 3, "FR_T1": 3, "FR_T2": 3, "FR_U": 2}
SIZES = {"G_": ("G_SIZE",), "TP_": ("TP_SIZE",), "O_": ("OUT_LEG",), "LO_": ("OUT_PER_LEG",), "T_": ("TRACK_SIZE",),
         "WM_": ("WM_SIZE",), "WV_": ("WV_SIZE",), "W3_": ("W3_SIZE",), "CT_": ("CT_SIZE",), "FR_": ("FR_SIZE",)}


@pytest.mark.parametrize("prefix", sorted(SIZES))
def test_slots_tile_their_array(prefix):
    size = getattr(slots, SIZES[prefix][0])
    taken = np.zeros(size, dtype=int)
    for name in dir(slots):
        if name.startswith(prefix) and name not in SIZES[prefix] and not name.endswith("_SIZE"):
            start = getattr(slots, name)
            taken[start:start + WIDTH.get(name, 1)] += 1
            assert start + WIDTH.get(name, 1) <= size, name
    assert np.all(taken == 1), f"{prefix}* slots overlap or leave gaps: {taken}"


def test_terrain_slots_hold_the_terrain():
    t = Terrain(slope=math.radians(10.0), downhill_azimuth=0.4, obstacle=Obstacle(distance=2.0, height=0.3))
    tp = t.kernel_data(0.15)[0]
    assert (tp[slots.TP_GX], tp[slots.TP_GY]) == pytest.approx(t.plane_gradient)
    assert tp[slots.TP_RAMP_NORMAL:slots.TP_RAMP_NORMAL + 3] == pytest.approx(t.plane_normal)
    assert tp[slots.TP_WALL_NORMAL:slots.TP_WALL_NORMAL + 3] == pytest.approx(-t.downhill)
    point = tp[slots.TP_WALL_POINT:slots.TP_WALL_POINT + 3]
    assert point[2] == pytest.approx(float(t.height(point[0] - 1e-9 * math.cos(0.4), point[1] - 1e-9 * math.sin(0.4))))
    assert tp[slots.TP_BLOCK_RISE] == pytest.approx(0.3 / math.cos(math.radians(10.0)))
    assert (tp[slots.TP_HAS_WALL], tp[slots.TP_HAS_GRID], tp[slots.TP_PAD_RADIUS]) == (1.0, 0.0, 0.15)
