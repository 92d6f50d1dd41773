"""Every column of T for every method equals the decision over its adjacency, from first principles."""

from __future__ import annotations

import numpy as np
import pytest

from landsafe.dispersion import decision_probabilities as dp
from landsafe.dispersion.adjacency import adjacency_matrix, stencil
from landsafe.dispersion.transition_matrix import gate_transition_matrix


def scores_with_holes(shape=(8, 9)):
    s = np.random.default_rng(5).uniform(0.0, 1.0, shape)
    s[0:5, 0:5] = np.nan            # a no-data block wider than the adjacency: its centre has no alternative
    s[-1, -1] = np.nan
    return s


def greedy_column(flat, nb, j):
    """Eq. 9 with the tie rule: the best finite neighbour, the first in stencil order (own cell
    first, then by distance) among equals; nowhere to go -> stay."""
    col = np.zeros(flat.size)
    finite = nb[np.isfinite(flat[nb])]
    col[finite[np.argmax(flat[finite])] if finite.size else j] = 1.0
    return col


@pytest.mark.parametrize("shape", [(8, 9), (11, 7)])  # wider and taller than square: a swapped axis fails
@pytest.mark.parametrize("method, lambda_break", [("greedy", 10), ("exact", 10), ("approximate", 10),
                                                  ("hybrid", 3), ("hybrid", 10)])
def test_every_column_is_the_decision_over_its_neighbours(method, lambda_break, shape):
    s = scores_with_holes(shape)
    eps, cell, radius = 0.12, 5.0, 10.0
    t, stats = gate_transition_matrix(s, cell, radius, eps, method=method, lambda_break=lambda_break)
    g = adjacency_matrix(s.shape, cell, radius).tocsc()
    dr, dc, _ = stencil(cell, radius)
    flat = s.ravel()
    max_lambda = 1 if method == "greedy" else 0
    for j in range(s.size):
        nb = g.indices[g.indptr[j]:g.indptr[j + 1]]
        col = np.zeros(s.size)
        if method == "greedy":
            r, c = divmod(j, shape[1])
            rr, cc = r + dr, c + dc
            ok = (rr >= 0) & (rr < shape[0]) & (cc >= 0) & (cc < shape[1])
            col = greedy_column(flat, (rr * shape[1] + cc)[ok], j)
        elif not np.isfinite(flat[nb]).any():
            col[j] = 1.0                                            # nowhere to go: the lander stays
        else:
            idx, p = dp.decision_probabilities(flat[nb], eps, method=method, lambda_break=lambda_break)
            col[nb[idx]] = p
            max_lambda = max(max_lambda, dp.candidates(flat[nb], eps).size)
        np.testing.assert_allclose(t[:, j].toarray().ravel(), col, atol=1e-15, err_msg=f"column {j}")
    assert stats["max_lambda"] == max_lambda and (max_lambda > 1 or method == "greedy")
    assert stats["nnz"] == t.nnz and stats["max_column_sum_error"] < 1e-12
    assert t[:, 2 * shape[1] + 2].toarray().ravel()[2 * shape[1] + 2] == 1.0  # the centre of the hole


@pytest.mark.parametrize("kwargs, match", [({"method": "best"}, "decision_method 'best'"),
                                           ({"eps": -0.1}, "half-width"), ({"eps": np.inf}, "half-width")])
def test_bad_method_or_eps_is_named(kwargs, match):
    args = {"scores": scores_with_holes(), "cell_size": 5.0, "radius": 10.0, "eps": 0.1} | kwargs
    with pytest.raises(ValueError, match=match):
        gate_transition_matrix(**args)
    with pytest.raises(ValueError, match="2-D"):
        gate_transition_matrix(np.zeros(9), 5.0, 10.0, 0.1)


def test_methods_give_different_matrices():
    s = scores_with_holes()
    mats = {m: gate_transition_matrix(s, 5.0, 10.0, 0.12, method=m, lambda_break=2)[0]
            for m in ("exact", "approximate", "hybrid")}
    assert abs(mats["exact"] - mats["approximate"]).max() > 1e-6
    assert abs(mats["exact"] - mats["hybrid"]).max() > 1e-9


def lunar_score_map(n: int, cell: float):
    """Score and eps of the benchmark's lunar-like terrain (per_term score, Table 8-7 errors)."""
    from landsafe.bench.dispersion import hazard_maps
    from landsafe.dispersion.score import score, score_divisors, score_error

    maps = hazard_maps(n, cell, "lunar")
    w, errors = (0.25, 0.5, 0.25), (2.5, 0.35, 5.0)
    d = score_divisors(maps["slope"], maps["roughness"], maps["illumination"], w, errors, "per_term")
    return score(maps["slope"], maps["roughness"], maps["illumination"], w, d), score_error(w, errors, d)


def full_list_columns(s: np.ndarray, cell: float, radius: float, eps: float) -> tuple[np.ndarray, np.ndarray]:
    """T column by column the way it was built before the candidate prefix: every candidate
    sorted, the exact integral over the full list. Returns T (dense) and lambda per column."""
    g = adjacency_matrix(s.shape, cell, radius).tocsc()
    flat = s.ravel()
    t = np.zeros((s.size, s.size))
    lam = np.zeros(s.size, dtype=int)
    for j in range(s.size):
        nb = g.indices[g.indptr[j]:g.indptr[j + 1]]
        idx, p = dp.decision_probabilities(flat[nb], eps)
        t[nb[idx], j] = p
        lam[j] = dp.candidates(flat[nb], eps).size
    return t, lam


def test_exact_columns_equal_the_full_candidate_lists_on_lunar_terrain():
    s, eps = lunar_score_map(30, 5.0)
    t, stats = gate_transition_matrix(s, 5.0, 70.0, eps)
    reference, lam = full_list_columns(s, 5.0, 70.0, eps)
    assert np.abs(t.toarray() - reference).max() <= 1e-12
    assert t.has_sorted_indices and stats["max_lambda"] == lam.max()
    # the sweep stops before the last candidates in most columns: the prefix is what is tested
    assert np.mean(np.diff(t.indptr) < lam) > 0.5


def test_exact_columns_redo_a_column_whose_prefix_is_short(monkeypatch):
    from landsafe.dispersion import transition_matrix as tm

    s, eps = lunar_score_map(20, 5.0)
    exact, _ = gate_transition_matrix(s, 5.0, 50.0, eps)
    # a bound that claims the sweep stops in the first t-segment: every prefix is too short
    monkeypatch.setattr(tm, "_log_bound_table", lambda bins: np.full((dp._MAX_SEGMENTS, bins), -100.0))
    redone, _ = gate_transition_matrix(s, 5.0, 50.0, eps)
    assert (abs(exact - redone) > 0).nnz == 0 and redone.nnz == exact.nnz


def test_exact_build_in_many_blocks_is_the_one_block_build(monkeypatch):
    """The exact kernel fills T block by block (grown in place): with room for one stencil of
    entries per call the build takes a call per few columns and must give the same matrix."""
    import landsafe.dispersion.transition_matrix as tm

    s = scores_with_holes((11, 7))
    one, stats_one = gate_transition_matrix(s, 5.0, 10.0, 0.12)
    monkeypatch.setattr(tm, "_BLOCK_ENTRIES", 1)
    many, stats_many = gate_transition_matrix(s, 5.0, 10.0, 0.12)
    assert stats_one == stats_many
    assert np.array_equal(one.indptr, many.indptr) and np.array_equal(one.indices, many.indices)
    assert np.array_equal(one.data, many.data)
