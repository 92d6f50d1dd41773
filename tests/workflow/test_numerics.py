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


def test_product_is_matmul_with_exactly_added_terms():
    """numerics.product: a @ b for the shapes the lander model uses, each entry the correctly
    rounded sum of the rounded products (no BLAS: the same bits on every CPU)."""
    import numpy as np
    import pytest

    from landsafe.numerics import norm, product

    rng = np.random.default_rng(4)
    a, b, v = rng.normal(size=(3, 3)), rng.normal(size=(3, 2)), rng.normal(size=3)
    assert product(a, b).shape == (3, 2) and np.allclose(product(a, b), a @ b, rtol=1e-15, atol=1e-15)
    assert product(a, v).shape == (3,) and np.allclose(product(a, v), a @ v, rtol=1e-15, atol=1e-15)
    assert product(v, a).shape == (3,) and np.allclose(product(v, a), v @ a, rtol=1e-15, atol=1e-15)
    # the terms 1e16, 1, -1e16 add exactly to 1 (added left to right they give 0)
    assert product([1e16, 1.0, -1e16], [1.0, 1.0, 1.0]) == 1.0
    assert norm([3.0, 4.0]) == 5.0
    with pytest.raises(ValueError, match=r"shapes \(3, 3\) and \(2,\) do not chain"):
        product(a, [1.0, 2.0])
