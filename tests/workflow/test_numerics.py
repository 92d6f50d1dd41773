"""landsafe.numerics.left_sum: the same float sum on every interpreter (Python 3.12 compensates sum())."""

from __future__ import annotations

import math

from landsafe.numerics import left_sum


def test_left_sum_adds_left_to_right():
    # left to right, 1e16 + 1 rounds back to 1e16; a compensated sum (3.12's sum, fsum) keeps the 1
    assert left_sum([1e16, 1.0, -1e16]) == 0.0
    assert math.fsum([1e16, 1.0, -1e16]) == 1.0
    assert left_sum([0.1] * 10) == 0.9999999999999999


def test_left_sum_keeps_types_and_start():
    import numpy as np

    assert left_sum([]) == 0 and left_sum([], 2.5) == 2.5
    vec = left_sum([np.array([1.0, 2.0]), np.array([3.0, 4.0])])
    assert isinstance(vec, np.ndarray) and vec.tolist() == [4.0, 6.0]


def test_platform_mass_is_the_left_to_right_sum():
    """The RLL platform mass of the plant: the 3.11 value on every interpreter (one ulp below 709.2)."""
    from pathlib import Path

    from landsafe.lander import load_lander_spec
    from landsafe.touchdown.plant import build_model

    spec = load_lander_spec(Path(__file__).resolve().parents[2] / "config" / "landers" / "rll.yaml")
    assert build_model(spec).platform_mass == 709.1999999999998
