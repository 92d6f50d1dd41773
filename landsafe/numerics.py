"""Interpreter-independent float arithmetic.

Python 3.12's built-in ``sum()`` adds floats with Neumaier compensation, Python 3.11's adds them
left to right, so the same ``sum(floats)`` differs in the last bits between the two. A touchdown
on a steep slope is chaotic enough to amplify one ulp of the platform mass into a 10 % change of a
sample's stroke (tests/workflow/test_interpreters.py found it), so every float sum that feeds a
result goes through :func:`left_sum`.

For the same reason the lander model's small matrix and vector products do not go through BLAS
(numpy's ``@``, ``np.dot``, ``np.linalg.norm``): OpenBLAS picks its kernels by CPU (with or
without FMA, another summation order), so a product differs in the last bit between machines
(``OPENBLAS_CORETYPE=Haswell`` against ``SkylakeX`` on one machine changed the leg array and every
touchdown after it). :func:`product` and :func:`norm` round each term and add them exactly
(``math.fsum``): the same bits on every CPU.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np


def left_sum(values: Iterable, start=0):
    """``start + v0 + v1 + ...`` added left to right, as ``sum`` did before Python 3.12."""
    total = start
    for v in values:
        total = total + v
    return total


def product(a, b) -> np.ndarray:
    """``a @ b`` for small 1-D / 2-D operands, each entry the exactly added rounded products."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    a2 = a[None, :] if a.ndim == 1 else a
    b2 = b[:, None] if b.ndim == 1 else b
    if a2.shape[1] != b2.shape[0]:
        raise ValueError(f"product: shapes {a.shape} and {b.shape} do not chain")
    out = np.array([[math.fsum((a2[i] * b2[:, j]).tolist()) for j in range(b2.shape[1])]
                    for i in range(a2.shape[0])])
    if a.ndim == 1 and b.ndim == 1:
        return out[0, 0]
    return out[0] if a.ndim == 1 else (out[:, 0] if b.ndim == 1 else out)


def norm(v) -> float:
    """Euclidean norm of a vector, CPU-independent (:func:`product`)."""
    return math.sqrt(float(product(v, v)))
