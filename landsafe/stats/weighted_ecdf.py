"""The weighted empirical CDF of eq. 6.9.

F_hat(y) = sum_i w_i [y_i <= y] / sum_i w_i. Tied values share one step whose height is the sum
of their weights; samples of zero weight carry no probability; NaN values (measures that a
failed run did not produce) are left out and counted in ``n_missing``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["WeightedEcdf", "weighted_ecdf", "check_weights"]


def check_weights(values, weights) -> tuple[np.ndarray, np.ndarray]:
    """Values and weights as float arrays of one shape; weights finite and >= 0 (else ValueError)."""
    y = np.asarray(values, dtype=float).ravel()
    w = np.ones_like(y) if weights is None else np.asarray(weights, dtype=float).ravel()
    if w.shape != y.shape:
        raise ValueError(f"values ({y.size}) and weights ({w.size}) differ in length")
    if not np.all(np.isfinite(w)):
        raise ValueError("weights must be finite (got NaN or inf)")
    if np.any(w < 0):
        raise ValueError(f"weights must be >= 0 (min {w.min()!r})")
    return y, w


@dataclass(frozen=True)
class WeightedEcdf:
    """Step function of eq. 6.9: ``x`` the distinct values, ``F`` the ECDF at them, ``p`` the step heights."""

    x: np.ndarray
    F: np.ndarray
    p: np.ndarray
    total_weight: float
    n: int
    n_missing: int

    def __call__(self, y) -> np.ndarray:
        """F_hat(y) (eq. 6.9): right-continuous, 0 below the smallest value."""
        idx = np.searchsorted(self.x, np.asarray(y, dtype=float), side="right")
        return np.where(idx > 0, self.F[np.maximum(idx - 1, 0)], 0.0)

    @property
    def midpoints(self) -> np.ndarray:
        """Hazen plotting positions F - p/2 at ``x``: inside (0, 1), so QQ transforms stay finite."""
        return self.F - 0.5 * self.p


def weighted_ecdf(values, weights=None) -> WeightedEcdf:
    """The weighted ECDF of eq. 6.9 (``weights=None``: the unweighted ECDF)."""
    y, w = check_weights(values, weights)
    keep = ~np.isnan(y)
    y, w = y[keep], w[keep]
    total = float(w.sum())
    if not total > 0:
        raise ValueError("the ECDF needs a positive total weight (all weights are zero or no valid values)")
    x, inverse = np.unique(y, return_inverse=True)
    p = np.bincount(inverse, weights=w, minlength=x.size) / total
    F = np.minimum(np.cumsum(p), 1.0)
    return WeightedEcdf(x=x, F=F, p=p, total_weight=total, n=int(y.size), n_missing=int((~keep).sum()))
