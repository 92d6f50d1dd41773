"""The HDA transition matrix T and the propagation p1 = T p0 (eq. 8.9; Annex A5 eq. (6)-(9)).

``T`` is n x n (n = cells of the landing zone), column-stochastic: column j holds the
probabilities that a vehicle above node j at the gate diverts to each node i. It is built
column by column from the implicit Global Score Matrix - the score map masked by the
adjacency stencil of :mod:`landsafe.dispersion.adjacency` (eq. 8) - and stored as
``scipy.sparse.csc_matrix``; nothing n x n is ever dense.

* ``greedy`` (eq. 9): ``t_{i*j} = 1`` for the best-scoring adjacent node. Tie rule: stay if the
  own cell is among the best, else the nearest, then the first in stencil order (north before
  south, west before east).
* stochastic (``exact`` / ``approximate`` / ``hybrid``): column j holds the decision
  probabilities of :mod:`landsafe.dispersion.decision_probabilities` for the adjacent scores.
  Equal scores are indistinguishable under sensor errors, so they share the probability.

A node without any adjacent cell with data (all NaN) keeps its mass: ``t_jj = 1``. A sequence of
gates (eq. 7) is applied one matrix after the other, never multiplied out (fill-in).
"""

from __future__ import annotations

import math

import numba
import numpy as np
import scipy.sparse as sp

from landsafe.dispersion import decision_probabilities as dp
from landsafe.dispersion.adjacency import stencil

_CHUNK = 1024  # nodes per kernel call: bounds the scratch memory to chunk x stencil entries


@numba.njit(cache=True)
def _columns_kernel(scores, nrows, ncols, dr, dc, start, stop, eps, greedy, out_rows, out_vals, out_count,
                    gl2x, gl2w, gl4x, gl4w, gl6x, gl6w, gl8x, gl8w, n_series, tol, seg_ratio, max_segments):
    n_st = dr.size
    cand_idx = np.empty(n_st, dtype=np.int64)
    cand_s = np.empty(n_st)
    work_c = np.empty((n_st, n_series + 1))
    work_mom = np.empty((max_segments, n_series + 1))
    probs = np.empty(n_st)
    max_lambda = 0
    for j in range(start, stop):
        slot = j - start
        r = j // ncols
        c = j - r * ncols
        m = 0
        best = -np.inf
        for s in range(n_st):
            rr = r + dr[s]
            cc = c + dc[s]
            if rr < 0 or rr >= nrows or cc < 0 or cc >= ncols:
                continue
            idx = rr * ncols + cc
            v = scores[idx]
            if math.isfinite(v):
                cand_idx[m] = idx
                cand_s[m] = v
                m += 1
                if v > best:
                    best = v
        if m == 0:
            out_rows[slot, 0] = j
            out_vals[slot, 0] = 1.0
            out_count[slot] = 1
            continue
        if greedy:
            # the stencil starts with the own cell and runs by distance: first best = tie rule
            for k in range(m):
                if cand_s[k] == best:
                    out_rows[slot, 0] = cand_idx[k]
                    out_vals[slot, 0] = 1.0
                    out_count[slot] = 1
                    break
            continue
        lam = 0
        for k in range(m):
            if cand_s[k] >= best - 2.0 * eps:
                cand_idx[lam] = cand_idx[k]
                cand_s[lam] = cand_s[k]
                lam += 1
        if lam > max_lambda:
            max_lambda = lam
        order = np.argsort(-cand_s[:lam], kind="mergesort")
        offs = np.empty(lam)
        for k in range(lam):
            v = (best - cand_s[order[k]]) / (2.0 * eps)
            offs[k] = min(max(v, 0.0), 1.0)
        dp._exact_kernel(offs, probs[:lam], work_c, work_mom, gl2x, gl2w, gl4x, gl4w, gl6x, gl6w,
                         gl8x, gl8w, n_series, tol, seg_ratio)
        n_out = 0
        for k in range(lam):
            if probs[k] > 0.0:
                out_rows[slot, n_out] = cand_idx[order[k]]
                out_vals[slot, n_out] = probs[k]
                n_out += 1
        out_count[slot] = n_out
    return max_lambda


def _gate_columns_python(scores, shape, dr, dc, start, stop, eps, method, lambda_break, out_rows, out_vals, out_count):
    """Approximate / hybrid columns (eq. 16-23): O(lambda^2) or more per node, plain numpy."""
    nrows, ncols = shape
    max_lambda = 0
    for j in range(start, stop):
        slot = j - start
        r, c = divmod(j, ncols)
        rr, cc = r + dr, c + dc
        ok = (rr >= 0) & (rr < nrows) & (cc >= 0) & (cc < ncols)
        idx = rr[ok] * ncols + cc[ok]
        col_scores = scores[idx]
        if not np.isfinite(col_scores).any():
            out_rows[slot, 0], out_vals[slot, 0], out_count[slot] = j, 1.0, 1
            continue
        sel, p = dp.decision_probabilities(col_scores, eps, method=method, lambda_break=lambda_break)
        max_lambda = max(max_lambda, dp.candidates(col_scores, eps).size)
        out_rows[slot, :sel.size] = idx[sel]
        out_vals[slot, :sel.size] = p
        out_count[slot] = sel.size
    return max_lambda


def gate_transition_matrix(scores: np.ndarray, cell_size: float, radius: float, eps: float,
                           method: str = "exact", lambda_break: int = 10) -> tuple[sp.csc_matrix, dict]:
    """T of one decision gate for a score map ``scores`` (2-D, NaN = no data).

    ``radius``: adjacency radius (m, :func:`landsafe.dispersion.adjacency.adjacency_radius`);
    ``eps``: score error half-width (``0`` or ``method="greedy"`` = greedy eq. 9).
    Returns T (csc, column-stochastic) and statistics (``nnz``, ``max_lambda``,
    ``max_column_sum_error``).
    """
    if method not in dp.METHODS:
        raise ValueError(f"dispersion.decision_method {method!r} unknown; choose one of {dp.METHODS}")
    if not math.isfinite(eps) or eps < 0:
        raise ValueError(f"score error half-width must be finite and >= 0 (got {eps})")
    scores = np.asarray(scores, dtype=float)
    if scores.ndim != 2:
        raise ValueError(f"score map must be 2-D (got shape {scores.shape})")
    shape = scores.shape
    n = scores.size
    flat = np.ascontiguousarray(scores.ravel())
    dr, dc, _ = stencil(cell_size, radius)
    greedy = method == "greedy" or eps == 0.0
    counts = np.empty(n, dtype=np.int64)
    rows_parts, vals_parts = [], []
    max_lambda = 0
    for start in range(0, n, _CHUNK):
        stop = min(n, start + _CHUNK)
        width = 1 if greedy else dr.size
        out_rows = np.empty((stop - start, width), dtype=np.int64)
        out_vals = np.empty((stop - start, width))
        out_count = np.empty(stop - start, dtype=np.int64)
        if greedy or method == "exact":
            lam = _columns_kernel(flat, shape[0], shape[1], dr, dc, start, stop, float(eps), greedy,
                                  out_rows, out_vals, out_count, *dp._GL[2], *dp._GL[4], *dp._GL[6], *dp._GL[8],
                                  dp._N_SERIES, dp.TRUNCATION_MASS, dp._SEGMENT_RATIO, dp._MAX_SEGMENTS)
        else:
            lam = _gate_columns_python(flat, shape, dr, dc, start, stop, float(eps), method, lambda_break,
                                       out_rows, out_vals, out_count)
        max_lambda = max(max_lambda, int(lam))
        keep = np.arange(width)[None, :] < out_count[:, None]
        rows_parts.append(out_rows[keep].astype(np.int32))
        vals_parts.append(out_vals[keep])
        counts[start:stop] = out_count
        del out_rows, out_vals
    indptr = np.concatenate([[0], np.cumsum(counts)])
    if indptr[-1] < np.iinfo(np.int32).max:  # keep 32-bit indices: scipy would upcast a mix
        indptr = indptr.astype(np.int32)
    rows = np.concatenate(rows_parts)
    del rows_parts
    vals = np.concatenate(vals_parts)
    del vals_parts
    t = sp.csc_matrix((vals, rows, indptr), shape=(n, n))
    t.sort_indices()
    col_sums = np.asarray(t.sum(axis=0)).ravel()
    stats = {"nnz": int(t.nnz), "max_lambda": 1 if greedy else max_lambda,
             "max_column_sum_error": float(np.abs(col_sums - 1.0).max())}
    return t, stats


def propagate(p0: np.ndarray, matrices: list[sp.spmatrix]) -> np.ndarray:
    """p_k = T_k ... T_1 p0 (eq. 8.9 for one gate, eq. 7 for a sequence); shape of ``p0`` kept."""
    p = np.asarray(p0, dtype=float).ravel()
    for t in matrices:
        if t.shape != (p.size, p.size):
            raise ValueError(f"transition matrix {t.shape} does not match {p.size} nodes")
        p = t @ p
    return p.reshape(np.shape(p0))
