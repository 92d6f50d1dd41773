"""The COM-to-leading-pad-line distance of ``landsafe.bench.pad_line`` (issue 21 item 3)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from landsafe.bench.pad_line import pad_line_distance
from landsafe.touchdown.config import ValidationConfig
from landsafe.touchdown.validation import run_drop_test


def test_distance_at_release_is_the_footprint_geometry(lem4c):
    """Drop test 2 at t = 0: the lander is upright with its COM on the body axis over the origin,
    pads 1 and 2 at +-45 deg from the downhill direction on the 1.194 m pad circle, so the COM is
    1.194 cos 45 deg = 0.844 m from their line, on the side of pads 3 and 4 (d > 0)."""
    res = run_drop_test(lem4c, 2, ValidationConfig(t_max=0.02))
    d = pad_line_distance(res.timeseries)
    r_fp = lem4c.footprint_diameter / 2.0
    assert d[0] == pytest.approx(r_fp * math.cos(math.radians(45.0)), abs=2e-3)
    # the trailing pads touch first and the lander tilts downhill: the COM moves towards the line
    assert np.all(np.diff(d[5:]) < 0.0)
