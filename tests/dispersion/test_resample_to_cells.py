"""Hazard rasters on the cell grid against a brute-force reading of the rule of 8.3 (module
docstring of ``landsafe.dispersion.hazard_maps``): per cell, the mean of the valid pixels whose
centres lie in it, else the pixel under the cell centre, else NaN. Grids and rasters are not
square, and zones reach beyond the raster."""

from __future__ import annotations

import numpy as np
import pytest
from affine import Affine

from landsafe.dispersion.hazard_maps import resample_to_cells
from landsafe.dispersion.initial_dispersion import CellGrid


def brute_force(values: np.ndarray, transform: Affine, grid: CellGrid) -> np.ndarray:
    out = np.full(grid.shape, np.nan)
    cs = grid.cell_size
    for i in range(grid.shape[0]):
        top, bottom = grid.y_max - i * cs, grid.y_max - (i + 1) * cs
        for j in range(grid.shape[1]):
            left, right = grid.x_min + j * cs, grid.x_min + (j + 1) * cs
            inside = []
            for r in range(values.shape[0]):
                for c in range(values.shape[1]):
                    x, y = transform @ (c + 0.5, r + 0.5)
                    if left <= x < right and bottom < y <= top and np.isfinite(values[r, c]):
                        inside.append(values[r, c])
            if inside:
                out[i, j] = np.mean(inside)
                continue
            col, row = ~transform @ (left + 0.5 * cs, top - 0.5 * cs)
            r, c = int(np.floor(row)), int(np.floor(col))
            if 0 <= r < values.shape[0] and 0 <= c < values.shape[1]:
                out[i, j] = values[r, c]
    return out


RASTER = Affine(10.0, 0.0, 0.0, 0.0, -10.0, 30.0)  # 10 m pixels, north-west corner (0, 30)


@pytest.mark.parametrize("grid", [
    CellGrid(x_min=-6.0, y_max=36.0, cell_size=4.0, shape=(11, 13)),   # finer cells, zone beyond every edge
    CellGrid(x_min=3.0, y_max=27.0, cell_size=7.0, shape=(3, 2)),      # inside, rows != cols
    CellGrid(x_min=-25.0, y_max=45.0, cell_size=25.0, shape=(2, 4)),   # coarser cells
])
def test_cell_values_are_the_brute_force_rule(grid):
    values = np.arange(12, dtype=float).reshape(3, 4) * 1.5 + 2.0  # 3 x 4 pixels, 40 m x 30 m
    values[1, 2] = np.nan
    got = resample_to_cells(values, RASTER, grid)
    assert got.shape == grid.shape
    np.testing.assert_allclose(got, brute_force(values, RASTER, grid), rtol=1e-15, equal_nan=True)


@pytest.mark.parametrize("grid", [
    CellGrid(x_min=0.0, y_max=100.0, cell_size=20.0, shape=(5, 1)),    # a column of 2 x 2 blocks
    CellGrid(x_min=22.0, y_max=38.0, cell_size=4.0, shape=(9, 2)),     # finer cells low on the raster
])
def test_a_raster_taller_than_wide_under_a_grid_taller_than_wide(grid):
    values = np.random.default_rng(5).uniform(0.0, 20.0, (10, 6))    # 10 rows x 6 columns of 10 m
    raster = Affine(10.0, 0.0, 0.0, 0.0, -10.0, 100.0)
    np.testing.assert_allclose(resample_to_cells(values, raster, grid), brute_force(values, raster, grid),
                               rtol=1e-15, equal_nan=True)


def test_one_valid_pixel_centre_is_the_cell_value_even_if_the_centre_pixel_has_none():
    """20 m cells of 2 x 2 pixels; in cell (0, 1) only the north-west pixel has data, and the cell
    centre (a pixel corner) falls on its south-east neighbour, which has none."""
    values = np.arange(24, dtype=float).reshape(4, 6)
    values[0, 3] = values[1, 2] = values[1, 3] = np.nan
    grid = CellGrid(x_min=0.0, y_max=30.0, cell_size=20.0, shape=(2, 3))
    raster = Affine(10.0, 0.0, 0.0, 0.0, -10.0, 30.0)
    got = resample_to_cells(values, raster, grid)
    assert got[0, 1] == values[0, 2]
    np.testing.assert_allclose(got, brute_force(values, raster, grid), rtol=1e-15, equal_nan=True)


def test_zone_off_the_raster_has_no_data():
    values = np.ones((3, 4))
    grid = CellGrid(x_min=500.0, y_max=30.0, cell_size=10.0, shape=(2, 3))
    assert np.isnan(resample_to_cells(values, RASTER, grid)).all()


def test_centres_of_a_grid_with_more_columns_than_rows():
    grid = CellGrid(x_min=100.0, y_max=50.0, cell_size=10.0, shape=(2, 3))
    x, y = grid.centres()
    np.testing.assert_array_equal(x, [[105.0, 115.0, 125.0]] * 2)
    np.testing.assert_array_equal(y, [[45.0] * 3, [35.0] * 3])
