"""The numbers of safety.md (Table 8-8 layout) from rows with chosen values.

Every cell is read back from the Markdown table: "estimate / 95 % bound" in percent with two
decimals for every mode and the composite (P_safe with its lower bound truncated down, P_fail
with its upper bound rounded up), "n/a" for a missing value, a failure risk never rounded to 0 %
or 100 %.
"""

from __future__ import annotations

import math

from landsafe.assessment.run import safety_markdown

HEADER = ("| Probability of safety with regard to ... | P_safe [%] without HDA: estimate / 95 % lower bound "
          "| P_safe [%] with HDA: estimate / 95 % lower bound | P_fail [%] without HDA: estimate / 95 % upper bound "
          "| P_fail [%] with HDA: estimate / 95 % upper bound | no terrain data [%] without / with "
          "| outside zone [%] without / with | thesis Table 8-8 [%] without / with | failure model |")


def row(mode, label, safe0, safe1, fail0, fail1, nodata=(0.01, 0.02), outside=(0.03, 0.04), thesis=(0.995, 0.999),
        bound=None):
    """A row; ``bound`` = (p_safe_lower_p0, p_safe_lower_p1, p_fail_upper_p0, p_fail_upper_p1), else NaN."""
    lo0, lo1, up0, up1 = bound or (math.nan,) * 4
    return {"mode": mode, "label": label, "p_safe_p0": safe0, "p_safe_p1": safe1, "p_fail_p0": fail0,
            "p_fail_p1": fail1, "p_nodata_p0": nodata[0], "p_nodata_p1": nodata[1], "p_outside_p0": outside[0],
            "p_outside_p1": outside[1], "thesis_p_safe_p0": thesis[0], "thesis_p_safe_p1": thesis[1],
            "p_safe_lower_p0": lo0, "p_safe_lower_p1": lo1, "p_fail_upper_p0": up0, "p_fail_upper_p1": up1}


def table(md: str) -> dict[str, list[str]]:
    """label -> the cells after it, from the Markdown table (header and rule left out)."""
    lines = [ln for ln in md.splitlines() if ln.startswith("| ")]
    assert lines[0] == HEADER
    out = {}
    for ln in lines[1:]:
        cells = [c.strip() for c in ln.strip("|").split("|")]
        out[cells[0]] = cells[1:]
    return out


def test_cells_are_estimate_and_bound_in_the_column_order():
    rows = [row("instability", "Instability", 0.987654, 0.99125, 0.002346, 0.00075,
                nodata=(0.0099, 0.0001), outside=(0.0001, 0.007), thesis=(0.9985, 0.9999),
                bound=(0.981234, 0.99001, 0.008766, 0.000751))]
    md = safety_markdown(rows, "S1", "RLL", fits={"instability": "lognormal CDF of 5 points"})
    assert md.splitlines()[0] == "# Probabilities of a safe landing: RLL at site S1 (layout of thesis Table 8-8)"
    # estimates rounded; the lower bound 98.1234 % truncated to 98.12, the upper bound 0.0751 % rounded up to 0.08
    assert table(md) == {"Instability": ["98.77 / 98.12", "99.12 / 99.00", "0.23 / 0.88", "0.07 / 0.08",
                                         "0.99 / 0.01", "0.01 / 0.70", "99.85 / 99.99",
                                         "lognormal CDF of 5 points"]}


def test_small_and_large_values_are_never_rounded_to_zero_or_one_hundred():
    rows = [row("primary_stroke", "Stroke", 0.99999, 1.0, 0.00001, 0.0, nodata=(math.nan, None),
                outside=(0.00005, 1e-4), thesis=(math.nan, math.nan), bound=(0.99999, 1.0, 0.00001, 0.0))]
    cells = table(safety_markdown(rows, "S1", "RLL"))["Stroke"]
    # 99.999 % is not 100 %, 0.001 % is not 0 %; exact 1 and 0 stay 100.00 and 0.00; 1e-4 is 0.01
    assert cells == ["> 99.99 / > 99.99", "100.00 / 100.00", "< 0.01 / < 0.01", "0.00 / 0.00", "n/a / n/a",
                     "< 0.01 / 0.01", "n/a / n/a", ""]


def test_bound_only_rows_say_so_and_a_missing_bound_is_na():
    rows = [row("secondary_tension", "Tension", 1.0, 1.0, 0.0, 0.0, bound=(0.987659, 0.999999, 0.012341, 4e-7)),
            row("any", "Any", 0.950019, math.nan, 0.049981, math.nan)]
    md = safety_markdown(rows, "S1", "RLL", bound_only=["secondary_tension"])
    t = table(md)
    # estimate 0 (none observed) beside its bound: 98.7659 % as a lower bound is 98.76, 1.2341 % as an upper 1.24
    assert t["Tension (bound only: no exceedance observed)"][:4] == ["100.00 / 98.76", "100.00 / > 99.99",
                                                                     "0.00 / 1.24", "0.00 / < 0.01"]
    # no bound given: n/a in the bound, never the estimate again
    assert t["Any"][:4] == ["95.00 / n/a", "n/a / n/a", "5.00 / n/a", "n/a / n/a"]
    assert t["Any"][4:6] == ["1.00 / 2.00", "3.00 / 4.00"]
    assert "Bound-only modes (secondary_tension)" in md


def test_composite_rule_is_stated():
    rows = [row("any", "Any", 0.8, 0.9, 0.2, 0.1)]
    assert "Composite: 1 - prod(1 - P_mode), every mode independent" in safety_markdown(rows, "S1", "RLL")
    md = safety_markdown(rows, "S1", "RLL", composite_rule="joint slope curve")
    assert "Composite: joint slope curve." in md


def test_composite_label_names_the_unfitted_modes_and_the_reasons_are_listed():
    rows = [row("instability", "Instability", 0.9, 0.95, 0.1, 0.05), row("any", "Any", 0.8, 0.9, 0.2, 0.1)]
    md = safety_markdown(rows, "S1", "RLL", unfitted={"primary_stroke": "too few points", "ground_contact": "none"})
    t = table(md)
    assert list(t) == ["Instability", "Any; excludes unfitted primary_stroke, ground_contact"]
    assert t["Any; excludes unfitted primary_stroke, ground_contact"][:4] == ["80.00 / n/a", "90.00 / n/a",
                                                                              "20.00 / n/a", "10.00 / n/a"]
    assert md.splitlines()[-1] == ("Modes without a fitted failure model (all unassessed): "
                                   "primary_stroke: too few points; ground_contact: none")
    assert "Bound-only" not in md and md.endswith("\n")
    assert "excludes unfitted" not in safety_markdown(rows, "S1", "RLL")
