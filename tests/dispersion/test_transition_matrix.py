"""Transition matrix T (eq. 8.9, A5 eq. 6-9): stochasticity, conservation, limits."""

from __future__ import annotations

import math

import numpy as np
import pytest
from affine import Affine

from landsafe.dispersion import decision_probabilities as dp
from landsafe.dispersion.adjacency import adjacency_matrix, adjacency_radius, footprint_radius, stencil
from landsafe.dispersion.hazard_maps import cell_hazard_maps, resample_to_cells
from landsafe.dispersion.initial_dispersion import CellGrid, initial_dispersion
from landsafe.dispersion.score import score, score_divisors, score_error
from landsafe.dispersion.transition_matrix import gate_transition_matrix, propagate


def random_scores(shape, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(0.0, 1.0, shape)


def test_table_8_7_radii():
    assert footprint_radius(1000.0, 20.0) == pytest.approx(176.3, abs=0.1)   # 8.3: "176 m radius"
    assert adjacency_radius(1000.0, 20.0, 60.0, 170.0) == 170.0
    assert adjacency_radius(500.0, 20.0, 60.0, 170.0) == pytest.approx(88.2, abs=0.1)
    dr, dc, dist = stencil(5.0, 170.0)
    assert dr[0] == 0 and dc[0] == 0 and np.all(np.diff(dist) >= 0)
    assert abs(dr.size - np.pi * 170.0 ** 2 / 25.0) / dr.size < 0.01


def test_adjacency_symmetric_and_masked():
    g = adjacency_matrix((12, 9), 5.0, 11.0)
    assert (g != g.T).nnz == 0
    assert g[0, 0] == 1 and g[2 * 9, 0] == 1 and g[2 * 9 + 1, 0] == 0   # 10 m in, 11.2 m out


@pytest.mark.parametrize("method", ["greedy", "exact", "approximate", "hybrid"])
def test_columns_sum_to_one_and_mass_conserved(method):
    s = random_scores((14, 11), 1)
    s[3, 4] = np.nan
    t, stats = gate_transition_matrix(s, 5.0, 12.0, 0.08, method=method, lambda_break=4)
    assert stats["max_column_sum_error"] < 1e-12
    assert np.all(t.data > 0)
    p0 = np.random.default_rng(2).dirichlet(np.ones(s.size)).reshape(s.shape) * 0.97
    p1 = propagate(p0, [t])
    assert p1.sum() == pytest.approx(p0.sum(), rel=1e-12)
    assert p1[3, 4] == 0.0                                          # nobody diverts to a no-data cell
    g = adjacency_matrix(s.shape, 5.0, 12.0)
    assert (t.astype(bool) > g.astype(bool)).nnz == 0               # only adjacent targets


def test_exact_columns_equal_decision_probabilities():
    s = random_scores((9, 10), 3)
    t, _ = gate_transition_matrix(s, 5.0, 15.0, 0.1, method="exact")
    g = adjacency_matrix(s.shape, 5.0, 15.0).tocsc()
    for j in (0, 37, 89):
        nb = g.indices[g.indptr[j]:g.indptr[j + 1]]
        idx, p = dp.decision_probabilities(s.ravel()[nb], 0.1)
        col = np.zeros(s.size)
        col[nb[idx]] = p
        np.testing.assert_allclose(t[:, j].toarray().ravel(), col, atol=1e-15)


def test_small_eps_recovers_greedy():
    s = random_scores((15, 15), 4)                                  # continuous scores: no ties
    greedy, _ = gate_transition_matrix(s, 5.0, 20.0, 0.0)
    near, _ = gate_transition_matrix(s, 5.0, 20.0, 1e-9, method="exact")
    assert abs(greedy - near).max() < 1e-12


def test_uniform_hazard_free_map():
    grid = CellGrid.centred((0.0, 0.0), (200.0, 200.0), 10.0)
    p0 = initial_dispersion(grid, (0.0, 0.0), 360.0, 240.0, 180.0)
    s = np.ones(grid.shape)
    # greedy: every cell ties with the own cell, and the tie rule stays
    t, _ = gate_transition_matrix(s, 10.0, 35.0, 0.0)
    np.testing.assert_array_equal(propagate(p0, [t]), p0)
    # stochastic: equal scores cannot be told apart -> uniform over the adjacent cells
    t, _ = gate_transition_matrix(s, 10.0, 35.0, 0.05, method="exact")
    g = adjacency_matrix(grid.shape, 10.0, 35.0)
    np.testing.assert_allclose(t.toarray(), (g / g.sum(axis=0)).toarray(), rtol=1e-12)


def test_single_safe_cell_attracts_all_mass():
    s = np.full((20, 20), 0.3)
    s[10, 9] = 0.9
    radius = 5.0 * np.hypot(10, 10) + 1.0                         # within reach of every node
    grid = CellGrid.centred((0.0, 0.0), (100.0, 100.0), 5.0)
    p0 = initial_dispersion(grid, (0.0, 0.0), 360.0, 240.0, 180.0)
    p1 = propagate(p0, [gate_transition_matrix(s, 5.0, radius, 0.0)[0]])
    assert p1[10, 9] == pytest.approx(p0.sum(), rel=1e-14)
    # a stochastic decision whose error cannot bridge the gap does the same
    p1 = propagate(p0, [gate_transition_matrix(s, 5.0, radius, 0.2, method="exact")[0]])
    assert p1[10, 9] == pytest.approx(p0.sum(), rel=1e-14)


def test_chain_of_gates():
    s = random_scores((12, 12), 5)
    t1, _ = gate_transition_matrix(s, 5.0, 30.0, 0.05)
    t2, _ = gate_transition_matrix(s, 5.0, 10.0, 0.01)
    p0 = np.full(s.shape, 1.0 / s.size)
    np.testing.assert_allclose(propagate(p0, [t1, t2]), (t2 @ (t1 @ p0.ravel())).reshape(s.shape), rtol=1e-13)
    assert propagate(p0, [t1, t2]).sum() == pytest.approx(1.0, rel=1e-12)


def test_score_eq_8_10_and_error():
    w, errors = (0.25, 0.5, 0.25), (2.5, 0.35, 5.0)
    slope, rough, ill = np.array([0.0, 10.0, 20.0]), np.array([0.0, -0.2, 1.0]), np.array([255.0, 100.0, 0.0])
    d = score_divisors(slope, rough, ill, w, errors, "joint")
    assert d[0] == d[1] == d[2] == pytest.approx(0.25 * 20 + 0.5 * 1.0 + 0.25 * 255)
    # roughness enters as a magnitude (eq. 7.10 is signed: a depression is a hazard too)
    np.testing.assert_allclose(score(slope, rough, ill, w, d), [1.0, 1 - (2.5 + 0.1 + 38.75) / d[0], 0.0])
    eps = score_error(w, errors, d)
    assert eps == pytest.approx(np.sqrt(0.625 ** 2 + 0.175 ** 2 + 1.25 ** 2) / d[0])
    # eq. 11 is the two-term, unit-weight, joint form
    d11 = score_divisors(slope, rough, ill, (1, 1, 0), errors, "joint")
    assert score_error((1, 1, 0), errors, d11) == pytest.approx(np.hypot(2.5, 0.35) / (20.0 + 1.0))
    dp_ = score_divisors(slope, rough, ill, w, errors, "per_term")
    np.testing.assert_allclose(dp_, (20.0, 1.0, 255.0))
    np.testing.assert_allclose(score(slope, rough, ill, w, dp_), [1.0, 1 - (0.125 + 0.1 + 0.25 * 155 / 255), 0.0])
    # a hazard that is flat to within its error is floored at the error bound
    assert score_divisors(slope, rough, np.full(3, 255.0), w, errors, "per_term")[2] == 5.0
    with pytest.raises(ValueError, match="normalisation"):
        score_divisors(slope, rough, ill, w, errors, "other")


def test_resample_block_mean_and_nearest():
    grid = CellGrid.centred((50.0, 50.0), (20.0, 20.0), 5.0)      # 4 x 4 cells, x 40..60, y 40..60
    fine = np.arange(100 * 100, dtype=float).reshape(100, 100)     # 1 m pixels, x 0..100, y 100..0
    out = resample_to_cells(fine, Affine(1.0, 0, 0.0, 0, -1.0, 100.0), grid)
    # cell (0, 0): x 40..45, y 55..60 -> rows 40..44, cols 40..44
    assert out[0, 0] == pytest.approx(fine[40:45, 40:45].mean())
    coarse = np.arange(16.0).reshape(4, 4)                         # 25 m pixels, x 0..100
    out = resample_to_cells(coarse, Affine(25.0, 0, 0.0, 0, -25.0, 100.0), grid)
    assert out[0, 0] == coarse[1, 1] and out[3, 3] == coarse[2, 2]
    fine[40:45, 40:45] = np.nan
    assert np.isnan(resample_to_cells(fine, Affine(1.0, 0, 0.0, 0, -1.0, 100.0), grid)[0, 0])
    t = Affine(1.0, 0, 0.0, 0, -1.0, 100.0)
    signed = np.where(np.arange(100)[None, :] % 2 == 0, 0.4, -0.4) * np.ones((100, 1))
    maps = cell_hazard_maps({"slope": (fine, t), "roughness": (signed, t), "illumination": (fine, t)}, grid)
    np.testing.assert_allclose(maps["roughness"], 0.4)            # a boulder and a pit do not cancel


def test_score_divisors_weigh_the_zone_maxima():
    """d_k of eq. 8.10 from the zone's maxima: sub-unit maxima, weights that do not sum to 1, the
    default normalisation, NaN cells ignored, and the two maps that admit no normaliser."""
    w, errors = (0.5, 1.0, 0.5), (0.0, 0.0, 0.0)  # sum(w) = 2
    slope, rough, ill = np.array([0.2, 0.4, np.nan]), np.array([0.1, -0.3, 0.0]), np.array([254.5, 255.0, 255.0])
    joint = 0.5 * 0.4 + 1.0 * 0.3 + 0.5 * 0.5  # every maximum below 1 (deg, m, DN)
    assert score_divisors(slope, rough, ill, w, errors) == pytest.approx((joint,) * 3)
    assert score_divisors(slope, rough, ill, w, errors, "per_term") == pytest.approx((0.8, 0.6, 1.0))
    # a map that is 0 everywhere with a zero error bound ranks nothing: its term drops out
    flat = score_divisors(np.zeros(3), rough, ill, w, errors, "per_term")
    assert flat[0] == math.inf
    assert score(np.zeros(3), rough, ill, w, flat)[0] == pytest.approx(1 - 1.0 * 0.1 / 0.6 - 0.5 * 0.5 / 1.0)
    with pytest.raises(ValueError, match="hazard-free"):
        score_divisors(np.zeros(3), np.zeros(3), np.full(3, 255.0), w, errors)
    with pytest.raises(ValueError, match="no valid cell"):
        score_divisors(np.full(3, np.nan), rough, ill, w, errors)
