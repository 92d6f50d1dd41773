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

from landsafe.bench.kerb import approach_figure, approach_tracks, leading_contacts
from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.validation.drop_tests import (DROP_TESTS, FACE_LOAD, drop_test_rows, drop_test_setup, face_delay,
                                                      leading_landing, run_drop_test)



@pytest.mark.parametrize("number", (1, 2, 3))
def test_leading_pads_are_the_downhill_ones(lem4c, number):
    lead, t_land, land, reach = leading_landing(lem4c, DROP_TESTS[number], ValidationConfig())
    # 2-2 orientation (Phi = -45 deg): legs 1 and 2; 1-2-1 (Phi = 0): leg 1 (Table 4-2)
    assert tuple(lead + 1) == DROP_TESTS[number].leading == ((1, 2) if number < 3 else (1,))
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


TEST_1_UPHILL = pytest.mark.xfail(strict=True, reason=(
    "issue 21, measured on both engines (docs/touchdown.md, \"Test 1's leading pads\"): on the 15 deg ramp the "
    "leading pads come down moving uphill along it (the legs ring after the trailing impact); the shared "
    "placement puts the face where the compiled pads clear it, 16 mm downhill of their landing, and both "
    "engines' pads stick short of it and first load it 60-80 ms later, when their crush is over. The Drake "
    "engine's tilted pads are caught 1 cm further uphill (test_only_a_tilted_pad_is_caught_uphill_of_the_"
    "placement); the compiled engine's pads, parallel to the ramp, land on the kerb's top at any face uphill"))


_RUNS: dict = {}


def _drop(lem4c, number, engine):
    """Drop test ``number`` at the defaults on ``engine``, run once for this module's tests."""
    if (number, engine) not in _RUNS:
        cfg = ValidationConfig(t_max=1.5 if engine == "compiled" else 0.25)
        _RUNS[number, engine] = run_drop_test(lem4c, number, cfg, TouchdownConfig(engine=engine))
    result = _RUNS[number, engine]
    assert result.status != "failed", result.reason
    return result


@pytest.mark.parametrize("number, engine", [pytest.param(1, "compiled", marks=TEST_1_UPHILL), (2, "compiled"),
                                            (3, "compiled"), pytest.param(1, "drake", marks=TEST_1_UPHILL),
                                            (2, "drake"), (3, "drake")])
def test_leading_pads_touch_down_into_the_face(lem4c, number, engine):
    """The face carries both leading pads (more than ``FACE_LOAD``) within 20 ms of their first
    ramp contact, before or after it (issue 21; a pad on the kerb's top never meets the face:
    face_delay is then inf). A touch is not enough: test 1's pads graze the face at 5.5 ms on
    the Drake engine with at most 0.19 kN."""
    result = _drop(lem4c, number, engine)
    delay = face_delay(result, DROP_TESTS[number].leading, FACE_LOAD)
    # the validation table reports the same delay against the thesis's "at once"
    (row,) = [r for r in drop_test_rows(number, result) if r["quantity"] == "face_load_delay"]
    assert row["thesis"] == 0.0 and row["ours"] == pytest.approx(1e3 * delay, abs=1e-4)
    assert delay <= 0.020, f"test {number} on {engine}: face carries the pads {1e3 * delay:.1f} ms after the ramp"


@pytest.mark.parametrize("engine", ("compiled", "drake"))
def test_test_1_face_loads_only_after_the_leading_crush(lem4c, engine):
    """Why test 1 misses, on both engines: its leading pads come down moving uphill along the ramp
    (compiled -1.9, Drake -1.0 m/s), and the face first carries them when their primary struts
    have done over 90 % of their crush; in tests 2 and 3 it carries them at the crush's onset
    (under 5 %). A sign error in the along-ramp axis or the face force fails it."""
    for number in (1, 2, 3):
        result = _drop(lem4c, number, engine)
        rows = leading_contacts(result, number)
        assert [r["leg"] for r in rows] == list(DROP_TESTS[number].leading)
        assert max(r["t_load"] - r["t_ground"] for r in rows) == pytest.approx(
            face_delay(result, DROP_TESTS[number].leading, FACE_LOAD), abs=1e-12)
        for r in rows:
            if number == 1:
                assert r["speed"] < -0.5 and r["crushed"] > 0.9 and r["max_face_force"] < FACE_LOAD, r
            else:
                assert r["crushed"] < 0.05 and r["max_face_force"] > 5.0 * FACE_LOAD, r


def test_test_1_leading_pad_sways_uphill_onto_the_ramp(lem4c, tmp_path):
    """``approach_tracks`` (the figure of ``bench validation --kerb``): with the kerb out of reach,
    test 1's pad 1 is farther downhill at the kerb's height than where it first meets the ramp:
    15 mm on the compiled engine, 1.4 mm on the Drake engine, whose tilted pad meets it with its
    uphill rim while a flat pad's sole would still be 45 mm up, and then turns flat, its joint going on 5 mm
    uphill. The placement's face stands 16 mm downhill of the compiled landing point."""
    height = ValidationConfig().obstacle_height
    tracks = approach_tracks(lem4c)
    for engine, (along, sole, face) in tracks.items():
        at_top = along[np.argmin(np.abs(sole - height))]
        assert at_top > (0.010 if engine == "compiled" else 0.0), (engine, at_top)
    assert tracks["drake"][0][-1] < -0.003
    assert tracks["compiled"][2] == pytest.approx(0.0162, abs=2e-3)
    approach_figure(tracks, height, tmp_path / "approach.png")
    assert (tmp_path / "approach.png").stat().st_size > 10_000


def test_only_a_tilted_pad_is_caught_uphill_of_the_placement(lem4c):
    """With the face 1 cm uphill of the shared placement (offset -0.01 m) the Drake engine's pads,
    tilted on their free ball joints, land on the kerb's edge and are caught in tests 1-3 within
    20 ms (test 1: 5.5 ms, 2.7 kN), while the compiled engine's pads, parallel to the ramp, land on
    its top in every test from an offset of -5 mm and never meet the face. So no one placement
    catches test 1's pads on both engines."""
    for number in (1, 2, 3):
        leading = DROP_TESTS[number].leading
        drake = run_drop_test(lem4c, number, ValidationConfig(t_max=0.25, obstacle_offset=-0.01),
                              TouchdownConfig(engine="drake"))
        assert face_delay(drake, leading, FACE_LOAD) <= 0.020, number
        compiled = run_drop_test(lem4c, number, ValidationConfig(obstacle_offset=-0.005))
        assert face_delay(compiled, leading) == math.inf, number
        # where they first land they stand on the top: their soles a kerb's height above the ramp
        ds = compiled.timeseries
        normal = drop_test_setup(lem4c, DROP_TESTS[number], ValidationConfig())[0].plane_normal
        for leg in leading:
            i0 = int((ds.pad_normal_force.sel(leg=leg).values > 0.0).argmax())
            sole = ds.pad_position.sel(leg=leg).values[i0] @ normal - lem4c.leg.footpad.thickness
            assert sole == pytest.approx(ValidationConfig().obstacle_height, abs=0.005), (number, leg, sole)
