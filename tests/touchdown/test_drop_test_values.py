"""Drop tests 1, 3, 4 of Table 4-2: outcomes and peaks within the bands the thesis's numbers allow.

The bands and their reason (+-20 % of the thesis values, issue #17) are in tests/drop_test_bands.py.
"""

from __future__ import annotations

import pytest

from drop_test_bands import BANDS, CAUGHT, OUTCOMES, REBOUND
from landsafe.touchdown.validation import drop_test_rows, run_drop_test


@pytest.fixture(scope="module")
def drop_rows(lem4c):
    out = {}
    for n in OUTCOMES:
        res = run_drop_test(lem4c, n)
        out[n] = (res, {r["quantity"]: r for r in drop_test_rows(n, res)})
    return out


@pytest.mark.parametrize("number", sorted(OUTCOMES))
def test_drop_test_outcome(drop_rows, number):
    res, rows = drop_rows[number]
    assert res.status == OUTCOMES[number], res.reason
    assert rows["outcome"]["ours"] == OUTCOMES[number]


@pytest.mark.parametrize("key", sorted(BANDS), ids=[f"test{n}-{q}" for n, q in sorted(BANDS)])
def test_drop_test_peak_in_thesis_band(drop_rows, key):
    number, quantity = key
    (lo, hi), source = BANDS[key]
    ours = drop_rows[number][1][quantity]["ours"]
    assert lo <= ours <= hi, f"test {number} {quantity} = {ours:.1f} mm outside [{lo:.1f}, {hi:.1f}] ({source})"


def test_drop_test_3_pad_caught_by_the_kerb(drop_rows):
    assert 0.0 <= drop_rows[3][1]["face_load_delay"]["ours"] <= CAUGHT[3]


def test_drop_test_4_rebounds(drop_rows):
    assert drop_rows[4][1]["rebound"]["ours"] == REBOUND[4]  # 5.2.5, t = 0.14 s


def test_drop_test_rows_read_the_right_channels(drop_rows):
    """Tension is the extension peak, compression the shortening peak, of the named strut."""
    for number, quantity, sign in ((4, "s_s11_tension", 1.0), (3, "s_s11_compression", -1.0)):
        res, rows = drop_rows[number]
        ext = res.timeseries.secondary_extension.sel(leg=1, strut=1).values
        assert rows[quantity]["ours"] == pytest.approx(1e3 * float((sign * ext).max()), abs=1e-4)
    res, rows = drop_rows[3]
    assert rows["s_p1"]["ours"] == pytest.approx(1e3 * float(res.timeseries.primary_stroke.sel(leg=1).max()),
                                                 abs=1e-4)
