"""The drop-test kerb where the leading pads land (issue 21 item 1; SPEC-INDEX "The drop-test obstacle").

The thesis's leading pads "touch down into the obstacle" at the leading impact (5.2.2-5.2.4,
Fig. 5-3, 5-6). ``drop_test_setup`` places the face from a first pass on the bare ramp
(``leading_landing``); both engines get that one placement. The Drake runs stop just past the
leading impact (t_max 0.25 s) to stay short.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from landsafe.bench.validation import face_delay
from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.validation.drop_tests import DROP_TESTS, drop_test_setup, leading_landing, run_drop_test

LEADING = {1: (1, 2), 2: (1, 2), 3: (1,)}
"""Leading legs (1-based): 2-2 orientation (Phi = -45 deg) legs 1 and 2, 1-2-1 (Phi = 0) leg 1 (Table 4-2)."""


@pytest.mark.parametrize("number", (1, 2, 3))
def test_leading_pads_are_the_downhill_ones(lem4c, number):
    lead, t_land, land, reach = leading_landing(lem4c, DROP_TESTS[number], ValidationConfig())
    assert tuple(lead + 1) == LEADING[number]
    # the trailing pads land at t = 0, the leading ones 0.1-0.15 s later (5.2.2-5.2.4: 0.11-0.16 s)
    assert np.all((t_land > 0.08) & (t_land < 0.17))
    # 2-2: legs 1 and 2 are mirror images about the downhill plane
    assert np.ptp(land) < 1e-3 and np.ptp(t_land) < 1e-9


@pytest.mark.parametrize("number", (1, 2, 3))
def test_face_stands_at_the_leading_rims_plus_the_offset(lem4c, number):
    """The face's along-ramp position is max(landing, reach) + r_pad + offset: moving the offset
    by 5 cm moves the face by 5 cm along the ramp, and the face is downhill of every landing rim."""
    cfg = ValidationConfig()
    terrain, _, _ = drop_test_setup(lem4c, DROP_TESTS[number], cfg)
    moved, _, _ = drop_test_setup(lem4c, DROP_TESTS[number], cfg.model_copy(update={"obstacle_offset": 0.05}))
    c = math.cos(terrain.slope)
    assert (moved.obstacle.distance - terrain.obstacle.distance) / c == pytest.approx(0.05, abs=1e-12)
    _, _, land, reach = leading_landing(lem4c, DROP_TESTS[number], cfg)
    s_face = terrain.obstacle.distance / c
    assert s_face == pytest.approx(max(land.max(), reach.max()) + lem4c.leg.footpad.radius + cfg.obstacle_offset)
    assert terrain.obstacle.depth == cfg.obstacle_depth and terrain.obstacle.height == cfg.obstacle_height


TEST_1_SWAY = pytest.mark.xfail(strict=True, reason=(
    "issue 21, measured: on the compiled engine test 1's leading pads swing 1.6 cm uphill along the "
    "ramp in their last 5 cm of descent (leg ringing after the trailing impact), so they land 1.6 cm "
    "short of a face they come down beside and stick (mu 0.5) until 0.16 s: face 59.5 ms after the "
    "ramp. A face at the landing point catches them on its top edge (docs/touchdown.md)"))


@pytest.mark.parametrize("number, engine", [pytest.param(1, "compiled", marks=TEST_1_SWAY), (2, "compiled"),
                                            (3, "compiled"), (1, "drake"), (2, "drake"), (3, "drake")])
def test_leading_pads_touch_the_face_at_the_leading_impact(lem4c, number, engine):
    """Both leading pads touch the face within 20 ms of their first ramp contact, before or after
    it (issue 21; a pad landing on the kerb's top never touches the face: face_delay is then inf)."""
    cfg = ValidationConfig(t_max=1.5 if engine == "compiled" else 0.25)
    result = run_drop_test(lem4c, number, cfg, TouchdownConfig(engine=engine))
    assert result.status != "failed", result.reason
    delay = face_delay(result, LEADING[number])
    assert delay <= 0.020, f"test {number} on {engine}: face {1e3 * delay:.1f} ms after the ramp"
