"""P0 of eq. 8.8: cell integrals against a fine Monte Carlo and the analytic zone mass."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import ndtr
from scipy.stats import multivariate_normal

from landsafe.dispersion.initial_dispersion import CellGrid, covariance, initial_dispersion, mass_inside


def test_table_8_7_axis_aligned_exact():
    grid = CellGrid.centred((1000.0, -500.0), (1000.0, 1000.0), 5.0)
    p0 = initial_dispersion(grid, grid.centre, 360.0, 240.0, 180.0)
    assert p0.shape == (200, 200)
    # azimuth 180: along track = north-south, sigma 120 m; cross track east-west, sigma 80 m
    analytic = (ndtr(500 / 80) - ndtr(-500 / 80)) * (ndtr(500 / 120) - ndtr(-500 / 120))
    assert p0.sum() == pytest.approx(analytic, rel=1e-13)
    assert mass_inside(grid, grid.centre, 360.0, 240.0, 180.0) == pytest.approx(analytic, rel=1e-14)
    # wider north-south than east-west; symmetric about the aim point
    rows = p0.sum(axis=1)
    cols = p0.sum(axis=0)
    assert np.sum(rows > 1e-3 * rows.max()) > np.sum(cols > 1e-3 * cols.max())
    np.testing.assert_allclose(p0, p0[::-1, ::-1], rtol=1e-12, atol=1e-300)


@pytest.mark.parametrize("azimuth", [180.0, 30.0, 117.0])
def test_cells_match_monte_carlo(azimuth):
    grid = CellGrid.centred((0.0, 0.0), (600.0, 400.0), 50.0)
    aim = (40.0, -25.0)
    p0 = initial_dispersion(grid, aim, 360.0, 240.0, azimuth)
    rng = np.random.default_rng(11)
    n = 2_000_000
    xy = rng.multivariate_normal(aim, covariance(360.0, 240.0, azimuth), size=n)
    col = np.floor((xy[:, 0] - grid.x_min) / grid.cell_size).astype(int)
    row = np.floor((grid.y_max - xy[:, 1]) / grid.cell_size).astype(int)
    ok = (col >= 0) & (col < grid.shape[1]) & (row >= 0) & (row < grid.shape[0])
    freq = np.bincount(row[ok] * grid.shape[1] + col[ok], minlength=grid.n_nodes).reshape(grid.shape) / n
    se = np.sqrt(p0 * (1 - p0) / n)
    assert np.all(np.abs(freq - p0) <= 4.5 * se + 1e-7)


@pytest.mark.parametrize("azimuth", [30.0, 117.0, 245.0])
def test_rotated_sum_equals_zone_mass(azimuth):
    grid = CellGrid.centred((0.0, 0.0), (500.0, 700.0), 10.0)
    aim = (30.0, 20.0)
    p0 = initial_dispersion(grid, aim, 360.0, 240.0, azimuth)
    zone = mass_inside(grid, aim, 360.0, 240.0, azimuth)
    assert p0.sum() == pytest.approx(zone, rel=1e-12)
    mvn = multivariate_normal(mean=aim, cov=covariance(360.0, 240.0, azimuth))
    lo = (grid.x_min, grid.y_max - grid.shape[0] * grid.cell_size)
    hi = (grid.x_min + grid.shape[1] * grid.cell_size, grid.y_max)
    assert zone == pytest.approx(mvn.cdf(hi, lower_limit=lo), abs=1e-6)   # Genz's algorithm, ~1e-6


def test_rotation_by_90_swaps_axes():
    grid = CellGrid.centred((0.0, 0.0), (400.0, 400.0), 20.0)
    a = initial_dispersion(grid, (0.0, 0.0), 360.0, 240.0, 0.0)
    b = initial_dispersion(grid, (0.0, 0.0), 360.0, 240.0, 90.0)
    np.testing.assert_allclose(a, b.T, rtol=1e-12)
    c = initial_dispersion(grid, (0.0, 0.0), 360.0, 240.0, 89.999999)   # quadrature path
    np.testing.assert_allclose(c, b, rtol=1e-6)


def test_bad_input():
    with pytest.raises(ValueError, match="3-sigma"):
        covariance(-1.0, 240.0, 0.0)
    with pytest.raises(ValueError, match="cell"):
        CellGrid.centred((0, 0), (1.0, 1.0), 5.0)
    assert math.isclose(CellGrid.centred((0, 0), (100.0, 50.0), 5.0).transform.a, 5.0)
