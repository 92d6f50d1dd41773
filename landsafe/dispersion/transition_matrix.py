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

The exact columns come from one numba kernel that writes them straight in CSC order. Its
sweep down t (``decision_probabilities._exact_kernel``) stops long before the last candidates
are reached (at 2.5 m cells about 600 of 6000 get a probability above 0), so per column it
sorts only the candidates the sweep can reach, chosen by a rigorous bound on G (the kernel
flags a short list and the column is then redone in full): the numbers are those of the full
candidate list, bit for bit.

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

_CHUNK = 1024  # nodes per call of the numpy methods: bounds their scratch to chunk x stencil entries
_BLOCK_ENTRIES = 1 << 22  # room for entries of T the exact kernel is given per call
_BOUND_BINS = 128  # offset bins of the stopping bound (a power of two: off * bins is exact)


def _stencil_runs(dr: np.ndarray, dc: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The stencil as row runs (d_row, first d_col, last d_col): a disk is one run per row."""
    rows = np.unique(dr)
    lo = np.array([dc[dr == d].min() for d in rows], dtype=np.int64)
    hi = np.array([dc[dr == d].max() for d in rows], dtype=np.int64)
    if int((hi - lo + 1).sum()) != dr.size:
        raise ValueError("adjacency stencil is not one contiguous run per row")
    return rows.astype(np.int64), lo, hi


def _log_bound_table(bins: int) -> np.ndarray:
    """``log min(1, low_s + (b + 1) / bins)`` for every t-segment s (low end ``low_s``) and
    offset bin b: an upper bound on ``log min(1, low_s + c)`` for every offset c in bin b."""
    seg = np.arange(dp._MAX_SEGMENTS)
    low = dp._SEGMENT_RATIO * dp._SEGMENT_RATIO ** seg
    return np.log(np.minimum(1.0, low[:, None] + (np.arange(bins)[None, :] + 1.0) / bins))


@numba.njit(cache=True)
def _greedy_columns(scores, nrows, ncols, dr, dc, rows):
    """Eq. 9 with the tie rule: ``rows[j]`` = the node a vehicle above node j diverts to."""
    for j in range(scores.size):
        r = j // ncols
        c = j - r * ncols
        best = -np.inf
        target = j
        # the stencil starts with the own cell and runs by distance: first best = tie rule
        for s in range(dr.size):
            rr = r + dr[s]
            cc = c + dc[s]
            if rr < 0 or rr >= nrows or cc < 0 or cc >= ncols:
                continue
            v = scores[rr * ncols + cc]
            if v > best and math.isfinite(v):
                best = v
                target = rr * ncols + cc
        rows[j] = target


@numba.njit(cache=True)
def _sort_by_offset(off, idx, m, out_off, out_idx, first):
    """``off[:m]`` ascending into ``out_off`` (``idx`` carried along into ``out_idx``).

    A counting sort into about 2 m buckets of equal width (monotone in the offset), then an
    insertion sort, which has only the few pairs within a bucket left to order: O(m) for
    offsets that are spread out, against O(m log m) for a comparison sort. ``first`` is
    scratch of at least 2 m + 2 entries. Ties may come out in any order.
    """
    top = 0.0
    for k in range(m):
        top = max(top, off[k])
    n_b = 2 * m
    scale = n_b / top if top > 0.0 else 0.0
    first[:n_b + 1] = 0
    for k in range(m):
        first[min(int(off[k] * scale), n_b - 1) + 1] += 1
    for b in range(n_b):
        first[b + 1] += first[b]
    for k in range(m):
        b = min(int(off[k] * scale), n_b - 1)
        out_off[first[b]] = off[k]
        out_idx[first[b]] = idx[k]
        first[b] += 1
    for k in range(1, m):
        v = out_off[k]
        if v >= out_off[k - 1]:
            continue
        i = out_idx[k]
        q = k
        while q > 0 and out_off[q - 1] > v:
            out_off[q] = out_off[q - 1]
            out_idx[q] = out_idx[q - 1]
            q -= 1
        out_off[q] = v
        out_idx[q] = i


def _row_max_table(scores: np.ndarray) -> np.ndarray:
    """Sparse table of row maxima: ``table[k, i, c] = max(scores[i, c:c + 2**k])`` over the finite
    scores (NaN and inf count as -inf), so the maximum of any run of a row is two look-ups."""
    finite = np.where(np.isfinite(scores), scores, -np.inf)
    levels = int(finite.shape[1]).bit_length()
    table = np.full((levels,) + finite.shape, -np.inf)
    table[0] = finite
    for k in range(1, levels):
        w = 1 << (k - 1)
        table[k, :, :finite.shape[1] - 2 * w + 1] = np.maximum(table[k - 1, :, :finite.shape[1] - 2 * w + 1],
                                                              table[k - 1, :, w:finite.shape[1] - w + 1])
    return table


@numba.njit(cache=True)
def _collect(scores, nrows, ncols, run_dr, run_lo, run_hi, r, c, best, eps, v_min, cand_off, cand_idx, hist):
    """Count the candidates of node (r, c) (A5 after eq. 11: score >= best - 2 eps) and keep
    those scoring at least ``v_min``: their offsets, indices and offset histogram.
    Returns (lambda, number kept)."""
    n_bins = hist.size
    threshold = best - 2.0 * eps
    hist[:] = 0
    lam = 0
    kept = 0
    for q in range(run_dr.size):
        rr = r + run_dr[q]
        if rr < 0 or rr >= nrows:
            continue
        base = rr * ncols
        for cc in range(max(0, c + run_lo[q]), min(ncols, c + run_hi[q] + 1)):
            v = scores[base + cc]
            if threshold <= v <= best:  # NaN and inf fail
                lam += 1
                if v >= v_min:
                    off = min(max((best - v) / (2.0 * eps), 0.0), 1.0)
                    cand_off[kept] = off
                    cand_idx[kept] = base + cc
                    kept += 1
                    hist[min(int(off * n_bins), n_bins - 1)] += 1
    return lam, kept


@numba.njit(cache=True)
def _stop_segment(hist, lam, log_bound, low_min, seg_ratio, log_tol):
    """Low end of the first t-segment by whose end the sweep has surely stopped, among the
    segments whose low end is at least ``low_min``; -1 if none.

    G(low_s) <= prod_b min(1, low_s + upper edge of bin b)^count_b (factors not in the
    histogram must be inactive there, i.e. have ``c >= 1 - low_min``)."""
    log_lam = math.log(lam)
    for s in range(log_bound.shape[0]):
        low = seg_ratio * seg_ratio ** s
        if low < low_min:
            break
        acc = log_lam
        for b in range(hist.size):
            if hist[b] > 0:
                acc += hist[b] * log_bound[s, b]
        if acc < log_tol:
            return low
    return -1.0


@numba.njit(cache=True)
def _exact_columns(scores, row_max, levels, nrows, ncols, run_dr, run_lo, run_hi, n_st, start, eps, rows, vals,
                   counts, log_bound, gl2x, gl2w, gl4x, gl4w, gl6x, gl6w, gl8x, gl8w, n_series, tol, seg_ratio,
                   max_segments):
    """Exact columns (A5 eq. 15) from node ``start`` on, written to ``rows``/``vals`` in CSC
    order (ascending row in each column) until the buffer may not hold another column.

    Per column only the candidates the sweep of ``_exact_kernel`` can reach are sorted: an
    upper bound on G from a histogram of the offsets gives the t-segment by whose end the
    sweep has stopped (``lambda G < TRUNCATION_MASS``), and only the offsets whose breakpoint
    lies above that segment's low end are passed - the kernel's numbers are those of the
    full list. The offsets are first computed only for candidates within ``2 eps CAP`` of the
    best (enough when the sweep stops above ``t = 1 - CAP``); otherwise all are collected.
    Should the bound not hold (it does up to rounding), the kernel says so and the column is
    redone with the full list. ``row_max``/``levels``: :func:`_row_max_table` and
    ``levels[n] = floor(log2 n)``. Returns (next node, entries written, max lambda).
    """
    cap = 0.5
    low_min = 1.0 - cap + 1e-9  # rounding margin of the score threshold below
    cand_off = np.empty(n_st)
    cand_idx = np.empty(n_st, dtype=np.int64)
    pre_off = np.empty(n_st)
    pre_idx = np.empty(n_st, dtype=np.int64)
    sorted_off = np.empty(n_st)
    sorted_idx = np.empty(n_st, dtype=np.int64)
    buckets = np.empty(2 * n_st + 2, dtype=np.int64)
    hist = np.zeros(log_bound.shape[1], dtype=np.int64)
    work_c = np.empty((n_st, n_series + 1))
    work_mom = np.empty((max_segments, n_series + 1))
    probs = np.empty(n_st)
    out_idx = np.empty(n_st, dtype=np.int64)
    out_p = np.empty(n_st)
    log_tol = math.log(0.5 * tol)  # a factor 2 margin for the rounding of G in the kernel
    pos = 0
    max_lambda = 0
    j = start
    while j < scores.size and pos + n_st <= rows.size:
        r = j // ncols
        c = j - r * ncols
        best = -np.inf
        for q in range(run_dr.size):
            rr = r + run_dr[q]
            if rr < 0 or rr >= nrows:
                continue
            a = max(0, c + run_lo[q])
            b = min(ncols - 1, c + run_hi[q])
            k = levels[b - a + 1]
            best = max(best, row_max[k, rr, a], row_max[k, rr, b - (1 << k) + 1])
        if best == -np.inf:  # nothing with data in view: the vehicle stays
            rows[pos] = j
            vals[pos] = 1.0
            counts[j] = 1
            pos += 1
            j += 1
            continue
        lam, kept = _collect(scores, nrows, ncols, run_dr, run_lo, run_hi, r, c, best, eps, best - 2.0 * eps * cap,
                             cand_off, cand_idx, hist)
        max_lambda = max(max_lambda, lam)
        low_limit = _stop_segment(hist, lam, log_bound, low_min, seg_ratio, log_tol)
        if low_limit < 0.0:  # the sweep may go below 1 - cap: every candidate is needed
            if kept < lam:
                lam, kept = _collect(scores, nrows, ncols, run_dr, run_lo, run_hi, r, c, best, eps, -np.inf,
                                     cand_off, cand_idx, hist)
            low_limit = _stop_segment(hist, lam, log_bound, -1.0, seg_ratio, log_tol)
        m = 0
        for k in range(kept):
            if 1.0 - cand_off[k] > low_limit:
                pre_off[m] = cand_off[k]
                pre_idx[m] = cand_idx[k]
                m += 1
        # ties are interchangeable: equal offsets get equal numbers whatever their order
        _sort_by_offset(pre_off, pre_idx, m, sorted_off, sorted_idx, buckets)
        n_seg = dp._exact_kernel(sorted_off[:m], lam, low_limit, probs, work_c, work_mom, gl2x, gl2w, gl4x,
                                 gl4w, gl6x, gl6w, gl8x, gl8w, n_series, tol, seg_ratio)
        if n_seg < 0:
            if kept < lam:
                lam, kept = _collect(scores, nrows, ncols, run_dr, run_lo, run_hi, r, c, best, eps, -np.inf,
                                     cand_off, cand_idx, hist)
            m = lam
            _sort_by_offset(cand_off, cand_idx, m, sorted_off, sorted_idx, buckets)
            dp._exact_kernel(sorted_off[:m], lam, low_limit, probs, work_c, work_mom, gl2x, gl2w, gl4x,
                             gl4w, gl6x, gl6w, gl8x, gl8w, n_series, tol, seg_ratio)
        n_out = 0
        for k in range(m):
            if probs[k] > 0.0:
                out_idx[n_out] = sorted_idx[k]
                out_p[n_out] = probs[k]
                n_out += 1
        by_row = np.argsort(out_idx[:n_out])
        for k in range(n_out):
            rows[pos + k] = out_idx[by_row[k]]
            vals[pos + k] = out_p[by_row[k]]
        counts[j] = n_out
        pos += n_out
        j += 1
    return j, pos, max_lambda


def _gate_columns_python(scores, shape, dr, dc, start, stop, eps, method, lambda_break):
    """Approximate / hybrid columns (eq. 16-23): O(lambda^2) or more per node, plain numpy.

    Returns (rows, values) of the columns in CSC order, the entries per column and max lambda.
    """
    nrows, ncols = shape
    max_lambda = 0
    rows, vals, counts = [], [], np.empty(stop - start, dtype=np.int64)
    for j in range(start, stop):
        r, c = divmod(j, ncols)
        rr, cc = r + dr, c + dc
        ok = (rr >= 0) & (rr < nrows) & (cc >= 0) & (cc < ncols)
        idx = rr[ok] * ncols + cc[ok]
        col_scores = scores[idx]
        if not np.isfinite(col_scores).any():
            sel_rows, p = np.array([j]), np.ones(1)
        else:
            sel, p = dp.decision_probabilities(col_scores, eps, method=method, lambda_break=lambda_break)
            max_lambda = max(max_lambda, dp.candidates(col_scores, eps).size)
            sel_rows = idx[sel]
        by_row = np.argsort(sel_rows)
        rows.append(sel_rows[by_row])
        vals.append(p[by_row])
        counts[j - start] = sel_rows.size
    return np.concatenate(rows), np.concatenate(vals), counts, max_lambda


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
    if n >= np.iinfo(np.int32).max:
        raise ValueError(f"score map of {n} cells is too large for 32-bit row indices")
    flat = np.ascontiguousarray(scores.ravel())
    dr, dc, _ = stencil(cell_size, radius)
    greedy = method == "greedy" or eps == 0.0
    max_lambda = 1 if greedy else 0
    if greedy:
        rows = np.empty(n, dtype=np.int32)
        _greedy_columns(flat, shape[0], shape[1], dr, dc, rows)
        vals, counts = np.ones(n), np.ones(n, dtype=np.int64)
    elif method == "exact":
        run_dr, run_lo, run_hi = _stencil_runs(dr, dc)
        log_bound = _log_bound_table(_BOUND_BINS)
        row_max = _row_max_table(scores)
        levels = np.array([max(k.bit_length() - 1, 0) for k in range(shape[1] + 1)], dtype=np.int64)
        counts = np.empty(n, dtype=np.int64)
        block = max(dr.size, _BLOCK_ENTRIES)
        rows, vals = np.empty(block, dtype=np.int32), np.empty(block)
        written = 0
        j = 0
        while j < n:
            if rows.size - written < block:
                # grown in place (realloc): the final arrays are never copied, and the pages
                # not yet written are not resident, so the peak stays near nnz x 12 bytes
                rows.resize(rows.size + max(block, rows.size // 2), refcheck=False)
                vals.resize(rows.size, refcheck=False)
            j, added, lam = _exact_columns(flat, row_max, levels, shape[0], shape[1], run_dr, run_lo, run_hi,
                                           dr.size, j, float(eps), rows[written:], vals[written:], counts,
                                           log_bound, *dp._GL[2], *dp._GL[4], *dp._GL[6], *dp._GL[8],
                                           dp._N_SERIES, dp.TRUNCATION_MASS, dp._SEGMENT_RATIO, dp._MAX_SEGMENTS)
            written += added
            max_lambda = max(max_lambda, int(lam))
        rows.resize(written, refcheck=False)
        vals.resize(written, refcheck=False)
    else:
        parts = [_gate_columns_python(flat, shape, dr, dc, start, min(n, start + _CHUNK), float(eps), method,
                                      lambda_break) for start in range(0, n, _CHUNK)]
        rows = np.concatenate([p[0] for p in parts]).astype(np.int32)
        vals = np.concatenate([p[1] for p in parts])
        counts = np.concatenate([p[2] for p in parts])
        max_lambda = max(p[3] for p in parts)
    indptr = np.concatenate([[0], np.cumsum(counts)])
    if indptr[-1] < np.iinfo(np.int32).max:  # keep 32-bit indices: scipy would upcast a mix
        indptr = indptr.astype(np.int32)
    t = sp.csc_matrix((vals, rows, indptr), shape=(n, n))
    col_sums = np.asarray(t.sum(axis=0)).ravel()
    stats = {"nnz": int(t.nnz), "max_lambda": max_lambda,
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
