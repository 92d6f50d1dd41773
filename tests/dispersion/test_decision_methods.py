"""decision_probabilities dispatches to the method it names, with its defaults; encounter rows."""

from __future__ import annotations

import numpy as np
import pytest

from landsafe.dispersion import decision_probabilities as dp
from landsafe.dispersion.encounter import encounter_table

SCORES = np.array([10.0 - 0.25 * k for k in range(14)] + [np.nan, -50.0])   # 14 candidates, 2 never
EPS = 2.0


def _expected(method, lambda_break=10):
    idx = dp.candidates(SCORES, EPS)
    c = dp.normalised_offsets(SCORES[idx], EPS)
    p = {"exact": dp.exact_probabilities, "approximate": dp.approximate_probabilities,
         "hybrid": lambda c: dp.hybrid_probabilities(c, lambda_break)}[method](c)
    return idx, p


@pytest.mark.parametrize("method", ["exact", "approximate", "hybrid"])
def test_method_is_the_named_one(method):
    idx, p = dp.decision_probabilities(SCORES, EPS, method=method)
    want_idx, want_p = _expected(method)
    assert want_idx.tolist() == list(range(14))
    assert idx.tolist() == want_idx[want_p > 0].tolist()
    np.testing.assert_allclose(p, want_p[want_p > 0], rtol=1e-14)
    assert p.dtype == np.float64 and idx.dtype.kind == "i"


def test_the_methods_differ_and_hybrid_defaults_to_lambda_break_10():
    exact = dp.decision_probabilities(SCORES, EPS, "exact")[1]
    assert exact.size == 14
    approx = dp.decision_probabilities(SCORES, EPS, "approximate")[1]
    hybrid = dp.decision_probabilities(SCORES, EPS, "hybrid")[1]
    assert np.abs(exact - approx).max() > 1e-4 and np.abs(exact - hybrid).max() > 1e-12
    np.testing.assert_allclose(hybrid, _expected("hybrid", 10)[1], rtol=1e-14)
    assert np.abs(hybrid - _expected("hybrid", 11)[1]).max() > 1e-15
    assert np.abs(hybrid - dp.decision_probabilities(SCORES, EPS, "hybrid", lambda_break=3)[1]).max() > 1e-6


def test_no_candidate_gives_empty_float_arrays_and_methods_are_named():
    idx, p = dp.decision_probabilities(np.full(4, np.nan), EPS)
    assert idx.size == 0 and p.shape == (0,) and p.dtype == np.float64
    idx, p = dp.decision_probabilities([0.5, 0.1], 0.01)   # a list is accepted
    assert idx.tolist() == [0] and p.tolist() == [1.0]
    with pytest.raises(ValueError, match=r"\('exact', 'approximate', 'hybrid'\)"):
        dp.decision_probabilities(SCORES, EPS, method="EXACT")


def test_encounter_rows_carry_every_key():
    p0, p1 = np.array([0.5, 0.25, 0.25]), np.array([0.7, 0.2, 0.1])
    maps = {"slope": np.array([1.0, 3.0, 5.0]), "illumination": np.array([9.0, 0.0, 3.0])}
    rows = encounter_table(p0, p1, maps, {"slope": 2.0, "illumination": 5.0})
    assert rows[0] == {"quantity": "slope", "direction": ">=", "threshold": 0.0, "threshold_unit": "deg",
                       "p_without_hda": pytest.approx(1.0), "p_with_hda": pytest.approx(1.0)}
    assert rows[2] == {"quantity": "slope", "direction": ">=", "threshold": 4.0, "threshold_unit": "deg",
                       "p_without_hda": pytest.approx(0.25), "p_with_hda": pytest.approx(0.1)}
    ill = [r for r in rows if r["quantity"] == "illumination"]
    assert [r["threshold"] for r in ill] == [0.0, 5.0, 10.0] and ill[0]["direction"] == "<="
    assert ill[1]["p_without_hda"] == pytest.approx(0.5) and ill[1]["p_with_hda"] == pytest.approx(0.3)
    assert [r["threshold"] for r in rows[:4]] == [0.0, 2.0, 4.0, 6.0] and rows[3]["p_without_hda"] == 0.0
    assert len(rows) == 4 + 3 and ill[0]["threshold_unit"] == "1"
