"""Cell means of the hazard rasters (8.3) against a direct loop over pixel centres."""

from __future__ import annotations

import numpy as np
import pytest
from affine import Affine

from landsafe.dispersion.hazard_maps import cell_hazard_maps, resample_to_cells
from landsafe.dispersion.initial_dispersion import CellGrid


def direct_means(values, transform, grid):
    """Mean of the finite pixels whose centres fall in each cell; the pixel under the centre otherwise."""
    out = np.full(grid.shape, np.nan)
    rows, cols = values.shape
    for i in range(grid.shape[0]):
        for j in range(grid.shape[1]):
            x0, x1 = grid.x_min + j * grid.cell_size, grid.x_min + (j + 1) * grid.cell_size
            y1, y0 = grid.y_max - i * grid.cell_size, grid.y_max - (i + 1) * grid.cell_size
            inside = []
            for r in range(rows):
                for c in range(cols):
                    x, y = transform @ (c + 0.5, r + 0.5)
                    if x0 <= x < x1 and y0 < y <= y1 and np.isfinite(values[r, c]):
                        inside.append(values[r, c])
            if inside:
                out[i, j] = np.mean(inside)
            else:
                c, r = ~transform @ (0.5 * (x0 + x1), 0.5 * (y0 + y1))
                if 0 <= r < rows and 0 <= c < cols:
                    out[i, j] = values[int(np.floor(r)), int(np.floor(c))]
    return out


@pytest.mark.parametrize("pixel, origin", [(1.0, (0.0, 30.0)), (2.5, (-1.0, 31.0)), (7.0, (3.0, 33.0))])
def test_every_cell_is_the_mean_of_its_pixel_centres(pixel, origin):
    rng = np.random.default_rng(3)
    grid = CellGrid.centred((12.0, 14.0), (15.0, 10.0), 5.0)        # 2 x 3 cells, x 4.5..19.5, y 9..19
    n = int(np.ceil(40 / pixel))
    values = rng.uniform(0.0, 10.0, (n, n))
    values[rng.uniform(size=values.shape) < 0.1] = np.nan
    transform = Affine(pixel, 0.0, origin[0], 0.0, -pixel, origin[1])
    got = resample_to_cells(values, transform, grid)
    assert got.shape == grid.shape
    np.testing.assert_allclose(got, direct_means(values, transform, grid), rtol=1e-12, equal_nan=True)


def test_zone_over_the_raster_edge_has_no_data_outside():
    grid = CellGrid.centred((10.0, 10.0), (20.0, 20.0), 5.0)        # x 0..20, y 0..20
    values = np.arange(100.0).reshape(10, 10)                       # 1 m pixels, x 5..15, y 15..5
    transform = Affine(1.0, 0.0, 5.0, 0.0, -1.0, 15.0)
    got = resample_to_cells(values, transform, grid)
    np.testing.assert_allclose(got, direct_means(values, transform, grid), equal_nan=True)
    assert np.isnan(got[0, 0]) and np.isnan(got[3, 3]) and np.isfinite(got[1:3, 1:3]).all()
    with pytest.raises(ValueError, match="2-D"):
        resample_to_cells(values.ravel(), transform, grid)


def test_hazard_maps_average_the_roughness_magnitude_only():
    grid = CellGrid.centred((5.0, 5.0), (10.0, 10.0), 2.0)          # 2 pixel columns per cell
    t = Affine(1.0, 0.0, 0.0, 0.0, -1.0, 10.0)
    signed = np.where(np.arange(10)[None, :] % 2 == 0, 0.4, -0.2) * np.ones((10, 1))
    maps = cell_hazard_maps({"slope": (-signed, t), "roughness": (signed, t), "illumination": (signed, t)}, grid)
    np.testing.assert_allclose(maps["roughness"], 0.3)              # |+0.4| and |-0.2| alternate
    np.testing.assert_allclose(maps["slope"], -0.1)                 # the others keep their sign
    np.testing.assert_allclose(maps["illumination"], 0.1)
    with pytest.raises(ValueError, match="illumination"):
        cell_hazard_maps({"slope": (signed, t), "roughness": (signed, t)}, grid)
