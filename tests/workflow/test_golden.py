"""Results identical: every output of the CI case study equals the committed golden summary in value.

The golden file was made from the code before the architecture refactor (issue 14); a change
of results that is meant regenerates it (``python tests/golden_summary.py --regenerate``, see
that module for what is compared and at which tolerance) and the diff of the golden JSON shows
which outputs moved."""

from __future__ import annotations

import json

import pytest

from golden_summary import GOLDEN, SIGNIFICANT, differences, summarise

@pytest.mark.workflow
def test_every_output_equals_the_golden_summary(ci_run):
    golden = json.loads(GOLDEN.read_text())
    assert golden["significant_digits"] == SIGNIFICANT, "golden file made at another tolerance: regenerate it"
    diffs = differences(golden["outputs"], summarise(ci_run / "results"))
    assert diffs == [], ("outputs differ from tests/data/ci_case_study_golden.json (if meant: "
                         "python tests/golden_summary.py --regenerate):\n" + "\n".join(diffs[:40]))


def _write(folder, cell: str, leaf: float):
    folder.mkdir(parents=True)
    (folder / "t.csv").write_text(f"# host: {folder}\nquantity,value\nslope,{cell}\n")
    (folder / "t.json").write_text(json.dumps({"p": leaf, "provenance": {"host": str(folder)}}))


@pytest.mark.parametrize("cell, leaf, moved", [("0.25", 1.0, []), ("0.26", 1.0, ["t.csv col:value"]),
                                                ("0.25", 1.0 + 1e-6, ["t.json key:p"])])
def test_the_comparison_sees_every_moved_value_and_ignores_provenance(tmp_path, cell, leaf, moved):
    import numpy as np

    from golden_summary import array_summary

    _write(tmp_path / "a", "0.25", 1.0)
    _write(tmp_path / "b", cell, leaf)
    diffs = differences(summarise(tmp_path / "a"), summarise(tmp_path / "b"))
    assert [d.split(":")[0] + ":" + d.split(":")[1] for d in diffs] == moved
    values = np.linspace(0.0, 30.0, 100)
    shifted = values.copy()
    shifted[17] += 1e-6                                   # one pixel, 3e-8 of the peak: above the tolerance
    assert array_summary(values)["hash"] != array_summary(shifted)["hash"]
    assert array_summary(values)["hash"] == array_summary(values + 1e-12)["hash"]   # below it
