"""Bands for the simulated drop tests 1, 3, 4 of Table 4-2 (used by the touchdown and end-to-end tests).

Band reason (issue #17's acceptance criterion): every peak within +-20 % of the thesis value
(5.2.2-5.2.5). Where the thesis reports a *range* (test 3's two secondary compressions 44 and
80 mm, test 4's two tensions 10 and 14 mm, measured on the two struts of leg 1), the band is
[0.8 lower, 1.2 upper] of that range. The thesis values are written here, not read from
``landsafe.touchdown.validation.DROP_TESTS``, so that an edit of the reference table cannot move
a band.
"""

from __future__ import annotations


def band(low_mm: float, high_mm: float | None = None) -> tuple[float, float]:
    """+-20 % around a thesis value, or around a thesis range."""
    high_mm = low_mm if high_mm is None else high_mm
    return 0.8 * low_mm, 1.2 * high_mm


#: (test, quantity of drop_tests.csv) -> (band in mm, thesis source)
BANDS = {
    (1, "s_p1"): (band(95.0), "5.2.2: 95 mm at t = 0.11 s"),
    (3, "s_p1"): (band(140.0), "5.2.4: 140 mm at t = 0.16 s"),
    (3, "s_s11_compression"): (band(44.0, 80.0), "5.2.4: 80 / 44 mm measured on the two struts"),
    (3, "s_s12_compression"): (band(44.0, 80.0), "5.2.4: 80 / 44 mm measured on the two struts"),
    (4, "s_s11_tension"): (band(10.0, 14.0), "5.2.5: 14 / 10 mm on the two struts"),
    (4, "s_s12_tension"): (band(10.0, 14.0), "5.2.5: 14 / 10 mm on the two struts"),
    (4, "s_p1"): (band(84.0), "5.2.5: 84 mm at t = 0.00 s"),
}
#: Table 4-2 / 5.2 outcomes; 5.2.5: test 4 bounces off the plate (rebound = 1)
OUTCOMES = {1: "stable", 3: "stable", 4: "stable"}
REBOUND = {4: 1.0}
#: ms: the face carries the leading pad within this of its landing (issue 21 item 1; 5.2.4: footpad 1
#: "touches down into the obstacle"). Test 1 misses on both engines (tests/touchdown/test_drop_test_kerb.py).
CAUGHT = {3: 20.0}
