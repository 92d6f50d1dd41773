"""Initial landing dispersion at the high gate, eq. 8.8 (thesis 8.3, Table 8-7 items 1-4).

The navigation error at the high gate is a bivariate Gaussian centred on the aim point with
standard deviations ``sigma_along = along_3sigma / 3`` and ``sigma_cross = cross_3sigma / 3``
along and across the ground track; the ground-track azimuth is measured clockwise from grid
north (180 deg = flying from north to south, Table 8-7 item 1). ``p_ij`` is the Gaussian's
integral over grid cell ij (eq. 8.8):

* axis-aligned ellipse (azimuth a multiple of 90 deg): the product of two normal-CDF
  differences, exact;
* otherwise: ``integral phi(x) [Phi((y1 - mu(y|x)) / s(y|x)) - Phi((y0 - mu(y|x)) / s(y|x))] dx``,
  exact in y (conditional normal) and 8-point Gauss-Legendre in x on sub-intervals no wider than
  half the smallest standard deviation (relative error far below 1e-12 for a Gaussian).

The zone is the cell grid of :class:`CellGrid`; the mass that falls outside it is reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from affine import Affine
from scipy.special import ndtr


@dataclass(frozen=True)
class CellGrid:
    """The landing-zone grid: ``shape`` = (rows, cols), north-up, ``cell_size`` in m.

    ``x_min``/``y_max`` are the west and north edges in the map CRS (m). Row 0 is the northern
    row, as in the GeoTIFFs; node index = ``row * cols + col`` (the thesis's vector p0).
    """

    x_min: float
    y_max: float
    cell_size: float
    shape: tuple[int, int]

    @classmethod
    def centred(cls, centre: tuple[float, float], size: tuple[float, float], cell_size: float) -> "CellGrid":
        """A zone of ``size`` = (east-west, north-south) m centred on ``centre`` = (x, y) m."""
        if cell_size <= 0:
            raise ValueError(f"cell_size must be > 0 (got {cell_size})")
        ncols = int(round(size[0] / cell_size))
        nrows = int(round(size[1] / cell_size))
        if ncols < 1 or nrows < 1:
            raise ValueError(f"landing zone {size} m holds no {cell_size} m cell")
        return cls(x_min=centre[0] - 0.5 * ncols * cell_size, y_max=centre[1] + 0.5 * nrows * cell_size,
                   cell_size=float(cell_size), shape=(nrows, ncols))

    @property
    def n_nodes(self) -> int:
        return self.shape[0] * self.shape[1]

    @property
    def transform(self) -> Affine:
        return Affine(self.cell_size, 0.0, self.x_min, 0.0, -self.cell_size, self.y_max)

    @property
    def centre(self) -> tuple[float, float]:
        return (self.x_min + 0.5 * self.shape[1] * self.cell_size,
                self.y_max - 0.5 * self.shape[0] * self.cell_size)

    def x_edges(self) -> np.ndarray:
        return self.x_min + self.cell_size * np.arange(self.shape[1] + 1)

    def y_edges(self) -> np.ndarray:
        """North to south."""
        return self.y_max - self.cell_size * np.arange(self.shape[0] + 1)

    def centres(self) -> tuple[np.ndarray, np.ndarray]:
        """Cell-centre coordinates (x, y), each of ``shape``."""
        x = self.x_min + self.cell_size * (np.arange(self.shape[1]) + 0.5)
        y = self.y_max - self.cell_size * (np.arange(self.shape[0]) + 0.5)
        return np.meshgrid(x, y)


def covariance(along_3sigma: float, cross_3sigma: float, azimuth_deg: float) -> np.ndarray:
    """Covariance C of eq. 8.8 in (east, north) coordinates, m^2."""
    if along_3sigma <= 0 or cross_3sigma <= 0:
        raise ValueError(f"3-sigma errors must be > 0 (got along {along_3sigma}, cross {cross_3sigma})")
    az = math.radians(azimuth_deg)
    along = np.array([math.sin(az), math.cos(az)])
    cross = np.array([math.cos(az), -math.sin(az)])
    return ((along_3sigma / 3.0) ** 2 * np.outer(along, along)
            + (cross_3sigma / 3.0) ** 2 * np.outer(cross, cross))


def _interval(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Phi(b) - Phi(a) for a <= b, taken on the side of the tail to keep relative precision."""
    a, b = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float))
    upper = a > 0
    return np.where(upper, ndtr(-a) - ndtr(-b), ndtr(b) - ndtr(a))


def _axis_aligned(azimuth_deg: float) -> bool:
    return abs(math.remainder(azimuth_deg, 90.0)) < 1e-9


def _strip_integrals(x_edges: np.ndarray, y_edges_desc: np.ndarray, cov: np.ndarray) -> np.ndarray:
    """Integral of N(0, cov) over every [x_k, x_k+1] x [y_l+1, y_l] (rotated case).

    Returns (len(y)-1, len(x)-1), rows north to south.
    """
    sxx, sxy, syy = cov[0, 0], cov[0, 1], cov[1, 1]
    sx = math.sqrt(sxx)
    slope = sxy / sxx
    s_cond = math.sqrt(syy - sxy * sxy / sxx)
    sigma_min = math.sqrt(np.linalg.eigvalsh(cov)[0])
    widths = np.diff(x_edges)
    n_sub = max(1, int(math.ceil(widths.max() / (0.5 * sigma_min))))
    gx, gw = np.polynomial.legendre.leggauss(8)
    # nodes of n_sub sub-intervals of every x-cell: (ncols, n_sub * 8)
    sub = (np.arange(n_sub)[:, None] + 0.5 * (gx[None, :] + 1.0)).ravel() / n_sub
    x = x_edges[:-1, None] + widths[:, None] * sub[None, :]
    w = widths[:, None] * np.tile(gw, n_sub)[None, :] * 0.5 / n_sub
    dens = np.exp(-0.5 * (x / sx) ** 2) / (sx * math.sqrt(2.0 * math.pi))
    mu = slope * x
    out = np.empty((y_edges_desc.size - 1, x_edges.size - 1))
    for row in range(out.shape[0]):
        lo = (y_edges_desc[row + 1] - mu) / s_cond
        hi = (y_edges_desc[row] - mu) / s_cond
        out[row] = np.sum(w * dens * _interval(lo, hi), axis=1)
    return out


def _gaussian_rectangles(x_edges, y_edges_desc, cov) -> np.ndarray:
    if abs(cov[0, 1]) <= 1e-12 * math.sqrt(cov[0, 0] * cov[1, 1]):
        sx, sy = math.sqrt(cov[0, 0]), math.sqrt(cov[1, 1])
        px = _interval(x_edges[:-1] / sx, x_edges[1:] / sx)
        py = _interval(y_edges_desc[1:] / sy, y_edges_desc[:-1] / sy)
        return py[:, None] * px[None, :]
    return _strip_integrals(x_edges, y_edges_desc, cov)


def initial_dispersion(grid: CellGrid, aim: tuple[float, float], along_3sigma: float, cross_3sigma: float,
                       azimuth_deg: float) -> np.ndarray:
    """P0 (eq. 8.8): probability of being above each cell at the high gate, shape ``grid.shape``.

    ``aim`` = (x, y) of the mean of the dispersion (Table 8-7 item 2, in map coordinates).
    """
    cov = covariance(along_3sigma, cross_3sigma, azimuth_deg)
    if _axis_aligned(azimuth_deg):
        cov = np.diag(np.diag(cov))  # drop the 1e-17 rounding of sin/cos
    return _gaussian_rectangles(grid.x_edges() - aim[0], grid.y_edges() - aim[1], cov)


def mass_inside(grid: CellGrid, aim: tuple[float, float], along_3sigma: float, cross_3sigma: float,
                azimuth_deg: float) -> float:
    """The Gaussian's mass over the whole zone, integrated as one rectangle (not cell by cell)."""
    cov = covariance(along_3sigma, cross_3sigma, azimuth_deg)
    if _axis_aligned(azimuth_deg):
        cov = np.diag(np.diag(cov))
    x = grid.x_edges()[[0, -1]] - aim[0]
    y = grid.y_edges()[[0, -1]] - aim[1]
    return float(_gaussian_rectangles(x, y, cov)[0, 0])
