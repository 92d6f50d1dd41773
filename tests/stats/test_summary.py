"""The Table 6-3 style summary of case records: rows, Markdown and the command line."""

from __future__ import annotations

import json

import pytest

from landsafe.stats.case_statistics import FAILURE_MODES
from landsafe.stats.summary import main, markdown_table, summary_rows


def _record(case, p, ub, failed=0):
    return {"case": case, "status_counts": {"stable": 10, "unstable": 0, "failed": failed},
            "modes": {m: {"estimate": p, "upper_bound": ub, "n": 300, "ess": 123.45} for m in FAILURE_MODES}}


RECORDS = [_record("RLL-S20-F-R-L", 0.25, 0.3, failed=2), _record("RLL-S05-F-R-L", 0.0125, 0.02),
           _record("LEM-4C-S10-F-R-L", 0.5, 0.55)]


def test_rows_are_grouped_by_series_and_sorted_by_slope():
    rows = summary_rows(RECORDS, "primary_stroke")
    assert [r["case"] for r in rows] == ["LEM-4C-S10-F-R-L", "RLL-S05-F-R-L", "RLL-S20-F-R-L"]
    assert rows[2] == {"case": "RLL-S20-F-R-L", "slope_deg": 20, "estimate": 0.25, "upper_bound": 0.3,
                       "n": 300, "ess": 123.45, "failed": 2}


def test_markdown_table_columns():
    table = markdown_table(summary_rows(RECORDS, "instability"), "instability")
    lines = table.splitlines()
    assert lines[0] == "| slope [deg] | P_instability | P_instability bound | N | ESS | failed runs | case |"
    assert lines[1] == "|---|---|---|---|---|---|---|"
    assert lines[3] == "| 5 | 0.0125 | 0.0200 | 300 | 123.5 | 0 | RLL-S05-F-R-L |"
    assert len(lines) == 5


def test_command_line_prints_every_mode_or_one(tmp_path, capsys):
    paths = []
    for i, rec in enumerate(RECORDS):
        paths.append(tmp_path / f"{i}.json")
        paths[-1].write_text(json.dumps(rec))
    assert main([str(p) for p in paths]) == 0
    out = capsys.readouterr().out
    assert all(f"\n{m}\n" in out for m in FAILURE_MODES) and out.count("| 20 | 0.2500 | 0.3000 |") == 5
    assert main([str(p) for p in paths] + ["--mode", "ground_contact"]) == 0
    out = capsys.readouterr().out
    assert "P_ground_contact" in out and "P_instability" not in out
    with pytest.raises(ValueError, match="unknown failure mode"):
        main([str(paths[0]), "--mode", "tipping"])


def test_command_line_help_names_the_command_and_its_arguments(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--help"])
    assert exit_.value.code == 0
    out = capsys.readouterr().out
    assert " ".join(out.split("\n\n")[0].split()) == ("usage: python -m landsafe.stats.summary [-h] [--mode MODE] "
                                                      "records [records ...]")
    assert "Markdown summary of per-case statistics" in out                    # the module docstring
    assert "results/statistics/{case}.json files" in out and "one failure mode (default: all)" in out
