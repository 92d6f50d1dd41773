"""Interpreter-independent float arithmetic.

Python 3.12's built-in ``sum()`` adds floats with Neumaier compensation, Python 3.11's adds them
left to right, so the same ``sum(floats)`` differs in the last bits between the two. A touchdown
on a steep slope is chaotic enough to amplify one ulp of the platform mass into a 10 % change of a
sample's stroke (tests/workflow/test_interpreters.py found it), so every float sum that feeds a
result goes through :func:`left_sum`.
"""

from __future__ import annotations

from collections.abc import Iterable


def left_sum(values: Iterable, start=0):
    """``start + v0 + v1 + ...`` added left to right, as ``sum`` did before Python 3.12."""
    total = start
    for v in values:
        total = total + v
    return total
