"""Sigmas of the robust plane that stay consistent under the 1 sigma_w inlier rule (eq. 7.5-7.13).

SPEC-INDEX "7.2 outlier rule": the inliers stay those of the thesis (|e_i| <= k sigma_w), but the
sigma of eq. 7.6 that feeds sigma_S (eq. 7.8) and sigma_R (eq. 7.13) must be consistent with
that truncation. Eq. 7.5 and 7.6 describe least squares on a fixed set of nodes; the inlier set
is chosen from the same heights, which truncates the residuals (eq. 7.6 under-estimates sigma^2)
and pulls the refit towards the three-node reference plane (the slope scatters more than eq. 7.5
says). Both effects are properties of the whole estimator (consensus, threshold, refit), so they
are taken from that estimator, not from a formula for a fixed design.

**Equivariance.** Consensus, threshold and refit commute with z -> a z + (plane) (exactly with
vertical distances, to first order in the candidate slopes' spread with the thesis's normal
distances). Under Gaussian noise of sigma on a plane, with the threshold at c sigma, the
gradient error is therefore sigma times that of unit noise with the threshold at c: its
covariance is sigma^2 f(c) (X^T X)^-1 along the fall line (f = 1 without truncation, eq. 7.5),
E[s^2] = m(c) sigma^2 for the s^2 of eq. 7.6, and the roughness of noise alone, R = the residual
of largest modulus among the footprint nodes {m} (eq. 7.9-7.11), has E[R^2] = V0(c) sigma^2.
f, m, V0 and the (1 - ALPHA) quantile Q(c) of |R| / sigma are tables per window geometry from a
seeded Monte Carlo at unit noise (:mod:`landsafe.terrain.sigma_calibration`).

**Per window** (:func:`calibrated_sigmas`), with the threshold t = k sigma_w and s^2 of eq. 7.6:

1. c solves m(c) / c^2 = s^2 / t^2 (the truncation point in noise units; m(c) / c^2 falls
   monotonically in c, so the root is unique), and sigma^2 = s^2 / m(c): the variance of the
   noise for which the threshold t truncates the inliers' residuals to the observed s^2. A
   feature (boulder, rim) inflates sigma_w, hence c, and the truncation fades (m, f -> 1); on
   noise alone c ~ 1.
2. sigma_g^2 = f(c) sigma^2 u^T (X^T X)^-1 u / r_DTM^2 (eq. 7.5 along the fall line, inflated by
   the refit's pull towards the reference plane), sigma_S = sigma_g cos^2 S (eq. 7.8).
3. sigma_R is the scatter of R as an estimate of the true roughness at p*, which R_ub = R +
   k sigma_R needs. If |R| / sigma exceeds Q(c), noise alone explains R at level ALPHA only, p*
   is fixed by a feature and the error of R is that of one node's prediction, sigma_R^2 =
   (1 + f(c) x*^T (X^T X)^-1 x*) sigma^2 (eq. 7.13 with the inflated plane covariance).
   Otherwise p* is the node noise made largest and sigma_R^2 = V0(c) sigma^2 (the order
   statistic, about 2 - 3 sigma: larger than eq. 7.13's one-node error).

The table ``cal`` has the rows of :data:`ROWS` over the columns c = C_GRID (the last, c = inf:
no truncation, the degenerate all-node fit of eq. 7.6, f = m = 1 exactly).
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["C_GRID", "ROWS", "ALPHA", "calibrated_sigmas"]

# Truncation points c (threshold / noise sigma) of the table; dense where f and m bend (c ~ 1-3).
C_GRID = np.array([0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.35, 1.5, 1.7, 1.9, 2.1, 2.4, 2.7, 3.0, 3.4, 3.9, 4.5,
                   5.2, 6.0, 7.0, 8.0, math.inf])
ROWS = ("m_over_c2", "m", "f", "V0", "Q")
ALPHA = 0.01    # level at which a roughness beyond the noise's (1 - ALPHA) quantile is a feature


@numba.njit(cache=True, nogil=True, error_model="numpy")
def calibrated_sigmas(s2, thr, qg, quad, r_abs, cal):
    """(sigma^2, sigma_g^2 in (height / pixel)^2, sigma_R^2) of one window (module docstring, steps 1-3).

    ``s2``: eq. 7.6; ``thr``: the inlier threshold k sigma_w (m; inf when all nodes were used);
    ``qg``: u^T (X^T X)^-1 u (pixels^-2); ``quad``: x*^T (X^T X)^-1 x* (eq. 7.12); ``r_abs``: |R|.
    """
    ratio = s2 / (thr * thr) if thr < math.inf else 0.0
    g = cal[0]
    last = g.size - 1
    # g falls from g[0] to g[last] = 0: the bracket [i, i + 1] of the root, u its position in it
    i, u = 0, 0.0
    if ratio >= g[0]:
        i, u = 0, 0.0          # heavier truncation than the table holds: its first column
    else:
        while i < last - 1 and g[i + 1] > ratio:
            i += 1
        u = (g[i] - ratio) / (g[i] - g[i + 1])
    m = cal[1, i] + u * (cal[1, i + 1] - cal[1, i])
    f = cal[2, i] + u * (cal[2, i + 1] - cal[2, i])
    v0 = cal[3, i] + u * (cal[3, i + 1] - cal[3, i])
    q = cal[4, i] + u * (cal[4, i + 1] - cal[4, i])
    sig2 = s2 / m
    var_r = (1.0 + f * quad) * sig2 if r_abs * r_abs > q * q * sig2 else v0 * sig2
    return sig2, f * sig2 * qg, var_r
