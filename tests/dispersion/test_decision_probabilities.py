"""Decision probabilities of Annex A5 against brute-force oracles and the thesis's examples."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from landsafe.dispersion import decision_probabilities as dp


def enumerated_q(c: np.ndarray) -> np.ndarray:
    """The thesis's Q matrix (Fig. 6) by brute-force enumeration of eq. (12)-(14).

    q_ij = sum over the subsets of the other active alternatives k <= j that are drawn from I_j
    (the rest drawn below it) of P(a_i in I_j) prod P(a_k in I_j) prod P(a_k not in I_j) / (1 + |subset|).
    """
    lam = c.size
    tau = np.append(1.0 - c, 0.0)
    q = np.zeros((lam, lam))
    for j in range(1, lam + 1):
        p_in = tau[j - 1] - tau[j]                     # eq. 12, in units of 2 eps
        for i in range(j):
            others = [k for k in range(j) if k != i]
            total = 0.0
            for n_in in range(len(others) + 1):
                for subset in itertools.combinations(others, n_in):
                    term = p_in ** (n_in + 1) / (n_in + 1)
                    for k in others:
                        if k not in subset:
                            term *= tau[j] + c[k]      # eq. 13
                    total += term
            q[i, j - 1] = total
    return q


def offsets(scores: np.ndarray, eps: float) -> np.ndarray:
    idx = dp.candidates(scores, eps)
    return dp.normalised_offsets(scores[idx], eps)


@pytest.mark.parametrize("lam", [1, 2, 3, 5, 8, 10])
@pytest.mark.parametrize("seed", [0, 1])
def test_exact_equals_enumerated_q_matrix(lam, seed):
    rng = np.random.default_rng(100 * lam + seed)
    c = np.sort(np.r_[0.0, rng.uniform(0.0, rng.uniform(0.05, 1.0), lam - 1)])
    q = enumerated_q(c)
    p = dp.exact_probabilities(c)
    np.testing.assert_allclose(p, q.sum(axis=1), rtol=0, atol=1e-12)
    np.testing.assert_allclose(dp.q_matrix(c), q, rtol=0, atol=1e-13)
    assert abs(p.sum() - 1.0) < 1e-12


def test_exact_with_ties_and_extreme_gaps():
    c = np.array([0.0, 0.0, 0.0, 0.3, 0.3, 0.999999, 1.0])
    q = enumerated_q(c)
    np.testing.assert_allclose(dp.exact_probabilities(c), q.sum(axis=1), atol=1e-12)
    assert dp.exact_probabilities(np.array([0.0, 1.0]))[1] == 0.0
    np.testing.assert_allclose(dp.exact_probabilities(np.zeros(3600)), 1 / 3600, rtol=1e-12)


@pytest.mark.parametrize("lam,width", [(20, 0.5), (50, 0.1), (50, 1.0)])
def test_exact_matches_monte_carlo(lam, width):
    rng = np.random.default_rng(lam)
    eps = 0.7
    scores = rng.uniform(0.0, 2 * eps * width, lam)
    idx = dp.candidates(scores, eps)
    assert idx.size == lam
    p = dp.exact_probabilities(dp.normalised_offsets(scores[idx], eps))
    n = 1_000_000
    counts = np.zeros(lam)
    for block in range(10):  # 10 x 1e5 draws keeps the memory small
        draws = scores[None, idx] + rng.uniform(-eps, eps, (n // 10, lam))
        counts += np.bincount(np.argmax(draws, axis=1), minlength=lam)
    freq = counts / n
    se = np.sqrt(np.maximum(p * (1 - p), 1e-12) / n)
    assert np.all(np.abs(freq - p) <= 4 * se + 1e-6), np.max(np.abs(freq - p) / se)
    assert abs(p.sum() - 1.0) < 1e-12


def test_exact_matches_exact_degree_q_matrix_for_large_lambda():
    rng = np.random.default_rng(5)
    for lam, width in [(160, 0.05), (160, 0.4), (100, 1.0)]:
        c = np.sort(np.r_[0.0, rng.uniform(0.0, width, lam - 1)])
        np.testing.assert_allclose(dp.exact_probabilities(c), dp.q_matrix(c).sum(axis=1), atol=1e-14)


def test_candidates_keep_the_touching_bound_and_the_input_order_of_ties():
    """A5: only an upper bound s + eps strictly below s_max - eps is out; equal scores keep their
    input order (the argsort must be stable: numpy's default reorders ties in a long list)."""
    eps = 0.125  # best - 2 eps = 0.75 exactly in binary
    scores = np.r_[np.full(40, 0.75), 1.0, np.full(40, 0.75), 0.7499, np.nan]
    assert list(dp.candidates(scores, eps)) == [40, *range(40), *range(41, 81)]
    assert dp.candidates(np.full(3, np.nan), eps).size == 0


@pytest.mark.parametrize("c", [np.zeros((2, 2)), np.zeros(0)])
def test_exact_refuses_a_list_that_is_not_1_d(c):
    with pytest.raises(ValueError, match="non-empty 1-D"):
        dp.exact_probabilities(c)


@pytest.mark.parametrize("c", [[0.1, 0.2], [0.0, 0.5, 0.4], [0.0, 1.5]])
def test_exact_refuses_offsets_that_do_not_ascend_from_0_to_at_most_1(c):
    with pytest.raises(ValueError, match="ascend from 0"):
        dp.exact_probabilities(np.array(c))


def thesis_example():
    """Annex A5 Fig. 7: 10 alternatives, evenly spaced by 0.4, eps = 2.0."""
    scores = 10.0 - 0.4 * np.arange(10)
    return scores, 2.0


def test_thesis_ten_alternatives_and_magnitude_estimate():
    scores, eps = thesis_example()
    idx, p = dp.decision_probabilities(scores, eps)
    assert list(idx) == list(range(10))
    assert np.all(np.diff(p) < 0)                    # decreasing with the rank (Fig. 7)
    assert dp.magnitude_index(-4, 10) == 10          # eq. 20 worked example
    assert p[9] < 1e-4 < p[8]                        # ... and it holds for the exact values
    assert abs(p.sum() - 1.0) < 1e-14


def test_thesis_accuracy_estimate_and_hybrid():
    scores, eps = thesis_example()
    c = offsets(scores, eps)
    exact = dp.exact_probabilities(c)
    i_err = dp.accuracy_index(-3, 10)
    assert i_err == 9                                # eq. 21 worked example
    hybrid = dp.hybrid_probabilities(c, i_err)
    assert abs(hybrid[0] - exact[0]) < 1e-3          # accuracy 1e-3 reached (Fig. 8)
    errors = [abs(dp.hybrid_probabilities(c, b)[0] - exact[0]) for b in range(1, 11)]
    assert errors[-1] < 1e-15                        # lambda_break = lambda: exact Q
    for p in (hybrid, dp.approximate_probabilities(c)):
        assert abs(p.sum() - 1.0) < 1e-12


def test_approximation_exact_for_two_and_order_of_magnitude_beyond():
    c = np.array([0.0, 0.37])
    np.testing.assert_allclose(dp.approximate_probabilities(c), enumerated_q(c).sum(axis=1), atol=1e-14)
    m = dp.approximation_matrix(c)
    np.testing.assert_allclose(m, enumerated_q(c), atol=1e-14)
    scores, eps = thesis_example()
    c = offsets(scores, eps)
    approx, exact = dp.approximate_probabilities(c), dp.exact_probabilities(c)
    ratio = approx[:9] / exact[:9]
    assert np.all((ratio > 0.5) & (ratio < 2.0))     # an order-of-magnitude estimate


def test_binomial_closed_form_equals_eq16_sum():
    for j, p_in, p_t in [(1, 0.3, 0.9), (5, 0.1, 0.7), (12, 0.02, 0.95)]:
        literal = sum(math.comb(j, v) * p_in ** v * p_t ** (j - v) for v in range(1, j + 1)) / j
        assert float(dp._binomial_term(j, p_in, np.array(p_t))) == pytest.approx(literal, rel=1e-13)


def test_pruning_and_small_eps_recovers_greedy():
    scores = np.array([0.2, 0.9, np.nan, 0.899, 0.5])
    idx, p = dp.decision_probabilities(scores, 1e-9)
    assert list(idx) == [1] and p[0] == 1.0
    idx = dp.candidates(scores, 0.01)
    assert list(idx) == [1, 3]                       # 0.5 and 0.2 can never be the maximum
    with pytest.raises(ValueError, match="half-width"):
        dp.decision_probabilities(scores, 0.0)
    with pytest.raises(ValueError, match="unknown"):
        dp.decision_probabilities(scores, 0.1, method="greedy")


def test_exact_kernel_on_a_prefix_equals_the_full_list_or_says_it_is_short():
    c = np.sort(np.random.default_rng(7).uniform(0.0, 1.0, 200))  # the sweep ends in segment 4
    c[0] = 0.0
    full = dp.exact_probabilities(c)
    outcomes = set()
    for s in range(8):
        low = dp._SEGMENT_RATIO * dp._SEGMENT_RATIO ** s
        prefix = np.ascontiguousarray(c[1.0 - c > low])
        out = np.empty(prefix.size)
        n_seg = dp._exact_kernel(prefix, c.size, low, out, np.empty((prefix.size, dp._N_SERIES + 1)),
                                 np.empty((dp._MAX_SEGMENTS, dp._N_SERIES + 1)), *dp._GL[2], *dp._GL[4],
                                 *dp._GL[6], *dp._GL[8], dp._N_SERIES, dp.TRUNCATION_MASS, dp._SEGMENT_RATIO)
        if n_seg < 0:
            outcomes.add("short")
        else:
            np.testing.assert_array_equal(out, full[:prefix.size])
            assert np.all(full[prefix.size:] == 0.0)
            outcomes.add("complete")
    assert outcomes == {"short", "complete"}


def literal_m(c: np.ndarray) -> np.ndarray:
    """M of eq. (16) written out: m_ij = (1/j) sum_v C(j, v) P(a_i in I_j)^v P~^(j - v), P~ the
    geometric mean of P(a_k not in I_j) = tau_{j+1} + c_k over the other k <= j (eq. 13, 18)."""
    lam = c.size
    tau = np.append(1.0 - c, 0.0)
    m = np.zeros((lam, lam))
    for j in range(1, lam + 1):
        p_in = tau[j - 1] - tau[j]
        for i in range(j):
            others = [tau[j] + c[k] for k in range(j) if k != i]
            p_t = float(np.prod(others)) ** (1.0 / len(others)) if others else 1.0
            m[i, j - 1] = sum(math.comb(j, v) * p_in ** v * p_t ** (j - v) for v in range(1, j + 1)) / j
    return m


@pytest.mark.parametrize("lam, seed", [(4, 0), (6, 1), (9, 2)])
def test_hybrid_is_exact_q_block_plus_the_residual_spread_like_m_prime(lam, seed):
    """Eq. (22)-(23) built from the brute-force Q and the literal M: the leading lambda_break
    rows get their exact Q_partial row sums, and the mass Q_partial misses (eq. 22) is spread
    over all rows in proportion to the row sums of M', M without its leading block."""
    rng = np.random.default_rng(7 + seed)
    x = rng.uniform(0.0, 0.9, lam - 3)
    c = np.sort(np.r_[0.0, 0.0, x, x[0]])  # ties: at the top (I_1 empty) and further down
    q, m = enumerated_q(c), literal_m(c)
    np.testing.assert_allclose(dp.approximation_matrix(c), m, rtol=1e-12, atol=1e-15)
    for b in range(1, lam):
        q_partial = q[:b, :b]
        m_prime = m.copy()
        m_prime[:b, :b] = 0.0
        want = (1.0 - q_partial.sum()) * m_prime.sum(axis=1) / m_prime.sum()
        want[:b] += q_partial.sum(axis=1)
        got = dp.hybrid_probabilities(c, b)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-15, err_msg=f"lambda_break {b}")
        assert got.sum() == pytest.approx(1.0, abs=1e-13)
    np.testing.assert_allclose(dp.hybrid_probabilities(c, lam), q.sum(axis=1), atol=1e-13)
    np.testing.assert_allclose(dp.hybrid_probabilities(c, lam + 5), q.sum(axis=1), atol=1e-13)
    with pytest.raises(ValueError, match="lambda_break"):
        dp.hybrid_probabilities(c, 0)


def test_hybrid_method_of_decision_probabilities():
    scores = np.array([0.62, np.nan, 0.70, 0.55, 0.68, 0.10])
    idx, p = dp.decision_probabilities(scores, 0.05, method="hybrid", lambda_break=2)
    assert list(idx) == [2, 4, 0]                    # 0.55 and 0.10 can never be the maximum
    np.testing.assert_allclose(p, dp.hybrid_probabilities(dp.normalised_offsets(scores[idx], 0.05), 2), rtol=1e-15)
    exact = dp.exact_probabilities(dp.normalised_offsets(scores[idx], 0.05))
    assert np.abs(p - exact).max() > 1e-3            # lambda_break = 2 of 3 is not yet exact ...
    _, p3 = dp.decision_probabilities(scores, 0.05, method="hybrid", lambda_break=3)
    np.testing.assert_allclose(p3, exact, atol=1e-13)  # ... 3 of 3 is


def test_an_alternative_that_can_only_tie_the_best_is_left_out():
    """s_k = s_1 - 2 eps: a_k's best realised score equals a_1's worst, so P(a_k) = 0 (eq. 15)."""
    for method in ("exact", "approximate", "hybrid"):
        idx, p = dp.decision_probabilities(np.array([0.5, 1.0, 0.75]), 0.25, method=method, lambda_break=1)
        assert list(idx) == [1, 2] and np.all(p > 0) and p.sum() == pytest.approx(1.0), method
