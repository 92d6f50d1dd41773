"""Every column of T for every method equals the decision over its adjacency, from first principles."""

from __future__ import annotations

import numpy as np
import pytest

from landsafe.dispersion import decision_probabilities as dp
from landsafe.dispersion.adjacency import adjacency_matrix
from landsafe.dispersion.transition_matrix import gate_transition_matrix


def scores_with_holes():
    s = np.random.default_rng(5).uniform(0.0, 1.0, (8, 9))
    s[0:5, 0:5] = np.nan            # a no-data block wider than the adjacency: its centre has no alternative
    s[7, 8] = np.nan
    return s


@pytest.mark.parametrize("method, lambda_break", [("exact", 10), ("approximate", 10), ("hybrid", 3),
                                                  ("hybrid", 10)])
def test_every_column_is_the_decision_over_its_neighbours(method, lambda_break):
    s = scores_with_holes()
    eps, cell, radius = 0.12, 5.0, 10.0
    t, stats = gate_transition_matrix(s, cell, radius, eps, method=method, lambda_break=lambda_break)
    g = adjacency_matrix(s.shape, cell, radius).tocsc()
    flat = s.ravel()
    max_lambda = 0
    for j in range(s.size):
        nb = g.indices[g.indptr[j]:g.indptr[j + 1]]
        col = np.zeros(s.size)
        if not np.isfinite(flat[nb]).any():
            col[j] = 1.0                                            # nowhere to go: the lander stays
        else:
            idx, p = dp.decision_probabilities(flat[nb], eps, method=method, lambda_break=lambda_break)
            col[nb[idx]] = p
            max_lambda = max(max_lambda, dp.candidates(flat[nb], eps).size)
        np.testing.assert_allclose(t[:, j].toarray().ravel(), col, atol=1e-15, err_msg=f"column {j}")
    assert stats["max_lambda"] == max_lambda > 1
    assert t[:, 2 * 9 + 2].toarray().ravel()[2 * 9 + 2] == 1.0       # the centre of the hole


def test_methods_give_different_matrices():
    s = scores_with_holes()
    mats = {m: gate_transition_matrix(s, 5.0, 10.0, 0.12, method=m, lambda_break=2)[0]
            for m in ("exact", "approximate", "hybrid")}
    assert abs(mats["exact"] - mats["approximate"]).max() > 1e-6
    assert abs(mats["exact"] - mats["hybrid"]).max() > 1e-9
