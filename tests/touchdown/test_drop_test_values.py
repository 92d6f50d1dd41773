"""Drop tests 1, 3, 4 of Table 4-2: outcomes and peaks within the bands the thesis's numbers allow.

Band reason (issue #17's acceptance criterion): every peak within +-20 % of the thesis value
(5.2.2-5.2.5). Where the thesis reports a *range* (test 3's two secondary compressions 44 and
80 mm, test 4's two tensions 10 and 14 mm, measured on the two struts of leg 1), the band is
[0.8 lower, 1.2 upper] of that range. The thesis values are written here, not read from
``DROP_TESTS``, so that an edit of the reference table cannot move the band.
"""

from __future__ import annotations

import pytest

from landsafe.touchdown.validation import drop_test_rows, run_drop_test


def band(low_mm: float, high_mm: float | None = None) -> tuple[float, float]:
    """+-20 % around a thesis value, or around a thesis range."""
    high_mm = low_mm if high_mm is None else high_mm
    return 0.8 * low_mm, 1.2 * high_mm


#: (test, quantity in drop_tests.csv) -> band (mm), thesis source
BANDS = {
    (1, "s_p1"): (band(95.0), "5.2.2: 95 mm at t = 0.11 s"),
    (3, "s_p1"): (band(140.0), "5.2.4: 140 mm at t = 0.16 s"),
    (3, "s_s11_compression"): (band(44.0, 80.0), "5.2.4: 80 / 44 mm measured on the two struts"),
    (3, "s_s12_compression"): (band(44.0, 80.0), "5.2.4: 80 / 44 mm measured on the two struts"),
    (4, "s_s11_tension"): (band(10.0, 14.0), "5.2.5: 14 / 10 mm on the two struts"),
    (4, "s_s12_tension"): (band(10.0, 14.0), "5.2.5: 14 / 10 mm on the two struts"),
    (4, "s_p1"): (band(84.0), "5.2.5: 84 mm at t = 0.00 s"),
}
#: Table 4-2 / 5.2: outcome; 5.2.5: test 4 bounces off the plate
OUTCOMES = {1: "stable", 3: "stable", 4: "stable"}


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


def test_drop_test_4_rebounds(drop_rows):
    assert drop_rows[4][1]["rebound"]["ours"] == 1.0  # 5.2.5, t = 0.14 s


def test_drop_test_rows_read_the_right_channels(drop_rows):
    """Tension is the extension peak, compression the shortening peak, of the named strut."""
    for number, quantity, sign in ((4, "s_s11_tension", 1.0), (3, "s_s11_compression", -1.0)):
        res, rows = drop_rows[number]
        ext = res.timeseries.secondary_extension.sel(leg=1, strut=1).values
        assert rows[quantity]["ours"] == pytest.approx(1e3 * float((sign * ext).max()), abs=1e-4)
    res, rows = drop_rows[3]
    assert rows["s_p1"]["ours"] == pytest.approx(1e3 * float(res.timeseries.primary_stroke.sel(leg=1).max()),
                                                 abs=1e-4)
