"""Failure maps onto dispersion cells: the mean over the pixel centres inside each cell, on
grids that are offset, not square, rotated, and with pixels around the cell grid."""

from __future__ import annotations

import math

import numpy as np
import pytest
from affine import Affine

from landsafe.assessment.safety import THESIS_TABLE_8_8, CellAggregate, aggregate_to_cells, landing_safety, safety_table


def block_means(p, r0, c0, ny, nx, k):
    """Mean and share of finite values of the k x k pixel blocks starting at (r0, c0)."""
    mean, share = np.empty((ny, nx)), np.empty((ny, nx))
    for i in range(ny):
        for j in range(nx):
            b = p[r0 + k * i:r0 + k * (i + 1), c0 + k * j:c0 + k * (j + 1)]
            mean[i, j], share[i, j] = np.nanmean(b), np.isfinite(b).mean()
    return mean, share


def test_cells_of_two_by_two_pixels_inside_a_taller_offset_map():
    """8 x 5 pixels of 1 m (origin x 100, y 58); 3 x 2 cells of 2 m from x 101, y 57: every cell
    holds a 2 x 2 block, the pixels around the cell grid (row 0, row 7, column 0) belong to none."""
    p = np.arange(40, dtype=float).reshape(8, 5) / 40.0
    p[2, 3] = np.nan
    pixels = Affine(1.0, 0.0, 100.0, 0.0, -1.0, 58.0)
    cells = Affine(2.0, 0.0, 101.0, 0.0, -2.0, 57.0)
    agg = aggregate_to_cells(p, pixels, cells, (3, 2))
    mean, share = block_means(p, 1, 1, 3, 2, 2)
    np.testing.assert_allclose(agg.p_fail, mean, rtol=1e-15)
    np.testing.assert_array_equal(agg.assessed, share)
    assert agg.assessed[0, 1] == 0.75                     # the NaN pixel: a quarter unassessed


@pytest.mark.parametrize("angle", [0.0, 30.0, -117.0])
def test_rotated_grids_give_each_cell_its_pixel_block(angle):
    """Grids rotated about an offset origin: the cells are 2 x 2 blocks of the pixel grid (and
    with cells = pixels, every cell is its own pixel)."""
    p = np.random.default_rng(4).uniform(0.0, 1.0, (6, 8))
    pixels = Affine.translation(350.0, -20.0) @ Affine.rotation(angle) @ Affine.scale(1.5, -1.5)
    agg = aggregate_to_cells(p, pixels, pixels @ Affine.translation(2, 0) @ Affine.scale(2), (3, 3))
    mean, share = block_means(p, 0, 2, 3, 3, 2)
    np.testing.assert_allclose(agg.p_fail, mean, rtol=1e-14)
    np.testing.assert_array_equal(agg.assessed, share)
    same = aggregate_to_cells(p, pixels, pixels, p.shape)
    np.testing.assert_array_equal(same.p_fail, p)


def test_cells_beyond_the_map_are_unassessed_and_small_cells_take_the_pixel_under_their_centre():
    p = np.array([[0.1, 0.2], [0.3, 0.4]])
    pixels = Affine(10.0, 0.0, 0.0, 0.0, -10.0, 20.0)
    far = aggregate_to_cells(p, pixels, Affine(10.0, 0.0, 500.0, 0.0, -10.0, 20.0), (2, 2))
    assert np.isnan(far.p_fail).all() and (far.assessed == 0).all()
    # 4 m cells from (2, 18): only cell (0, 0) holds a pixel centre, (5, 15); the others take the
    # pixel under their centre, e.g. (8, 16) and (12, 16) -> pixels (0, 0) and (0, 1)
    small = aggregate_to_cells(p, pixels, Affine(4.0, 0.0, 2.0, 0.0, -4.0, 18.0), (2, 3))
    np.testing.assert_array_equal(small.p_fail, [[0.1, 0.1, 0.2], [0.1, 0.1, 0.2]])
    np.testing.assert_array_equal(small.assessed, np.ones((2, 3)))
    with pytest.raises(ValueError, match="2-D"):
        aggregate_to_cells(p.ravel(), pixels, pixels, (2, 2))


def test_thesis_columns_are_table_8_8_in_both_dispersions_and_nan_elsewhere():
    res = landing_safety(np.array([[0.5, 0.5]]), CellAggregate(np.array([[0.1, 0.0]]), np.ones((1, 2))))
    rows = safety_table({m: {"p0": res, "p1": res} for m in (*THESIS_TABLE_8_8, "any")}, {})
    for r in rows:
        if r["mode"] == "any":
            assert math.isnan(r["thesis_p_safe_p0"]) and math.isnan(r["thesis_p_safe_p1"])
        else:
            p0, p1 = THESIS_TABLE_8_8[r["mode"]]
            assert (r["thesis_p_safe_p0"], r["thesis_p_safe_p1"]) == (pytest.approx(p0 / 100), pytest.approx(p1 / 100))
    assert rows[0]["thesis_p_safe_p1"] == pytest.approx(0.9999)  # instability with HDA: 99.99 %
