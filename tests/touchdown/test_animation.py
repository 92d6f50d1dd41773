"""Touchdown animations (landsafe.touchdown.animation): the rerun is the simulated run, the page holds
the scene and the recorded motion, and it renders in headless chromium."""

from __future__ import annotations

import numpy as np
import pytest

from browser_helpers import require_chromium, scene_bytes, screenshot
from landsafe.touchdown.animation import record_trajectory, write_animation
from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.engines import simulate_touchdown
from landsafe.touchdown.plant import build_model
from landsafe.touchdown.validation.drop_tests import DROP_TESTS, drop_test_setup


@pytest.fixture(scope="module")
def drop_test_3(lem4c):
    """Drop test 3 (1-2-1 onto a 20 deg ramp with the obstacle), the first 0.4 s."""
    cfg = ValidationConfig()
    terrain, cond, mu = drop_test_setup(lem4c, DROP_TESTS[3], cfg)
    settings = TouchdownConfig(t_max=0.4)
    result = simulate_touchdown(lem4c, terrain, cond, soil="R", gravity=cfg.gravity, settings=settings, mu=mu)
    trajectory = record_trajectory(lem4c, terrain, cond, soil="R", gravity=cfg.gravity, settings=settings, mu=mu)
    return terrain, result, trajectory


def test_rerun_ends_in_the_simulated_state(drop_test_3):
    _, result, trajectory = drop_test_3
    assert np.array_equal(trajectory.final_state, result.final_state)
    assert trajectory.times[0] == 0.0 and np.all(np.diff(trajectory.times) > 0)
    assert trajectory.times[-1] == pytest.approx(result.simulated_time)


def test_recorded_strokes_follow_the_run(lem4c, drop_test_3):
    """The frames carry the primary strokes: their maximum is the run's primary_stroke measure,
    up to what a 10 ms frame spacing can miss of the peak."""
    _, result, trajectory = drop_test_3
    index = build_model(lem4c).index
    strokes = trajectory.positions[:, index[:, 2]]
    assert strokes[0] == pytest.approx(np.zeros(lem4c.n_legs))
    assert 0.9 * result.measures["primary_stroke"] <= strokes.max() <= result.measures["primary_stroke"] + 1e-12


def test_page_holds_scene_and_animation(lem4c, drop_test_3, tmp_path):
    terrain, _, trajectory = drop_test_3
    path = write_animation(tmp_path / "test3.html", lem4c, terrain, trajectory, title="drop test 3")
    scene = scene_bytes(path.read_text())
    for name in (b"/drake/terrain/surface", b"/drake/terrain/obstacle", b"/drake/lander/platform",
                 *(f"/drake/lander/{part}_{i}/{geom}_{i}".encode() for i in range(1, lem4c.n_legs + 1)
                   for part, geom in (("upper", "upper_tube"), ("lower", "lower_tube"), ("lower", "footpad")))):
        assert name in scene, name
    assert b"set_animation" in scene
    assert not list(tmp_path.glob(".*.tmp")), "temporary file left behind"


@pytest.mark.browser
def test_page_renders_in_chromium(lem4c, drop_test_3, tmp_path):
    """A screenshot shows the lander: gold platform pixels and red pistons on a non-uniform image."""
    import matplotlib.image as mpimg

    exe = require_chromium()
    terrain, _, trajectory = drop_test_3
    page = write_animation(tmp_path / "test3.html", lem4c, terrain, trajectory)
    img = mpimg.imread(screenshot(exe, page, tmp_path / "shot.png"))[:, :, :3]
    assert img.std() > 0.05, "blank screenshot"
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    gold = (r > 0.55) & (g > 0.4) & (b < 0.35) & (r - b > 0.3)
    red = (r > 0.45) & (g < 0.25) & (b < 0.25)
    assert gold.mean() > 1e-3 and red.mean() > 1e-4, (gold.mean(), red.mean())
