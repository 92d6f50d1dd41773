"""The sensitivity sweeps of ``landsafe.bench validation`` run the validation stage's set-up."""

from __future__ import annotations

import numpy as np

from landsafe.bench.validation import GAPS, obstacle_sweep
from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.validation import run_drop_test


def test_obstacle_sweep_at_the_default_gap_is_the_validation_run(lem4c):
    rows = obstacle_sweep()
    assert len(rows) == 3 * len(GAPS)
    default = [r for r in rows if r["gap"] == ValidationConfig().obstacle_gap]
    for row in default:
        ref = run_drop_test(lem4c, row["test"], settings=TouchdownConfig())
        assert row["status"] == ref.status
        for key in ("primary_stroke", "stability_distance", "max_tilt"):
            np.testing.assert_equal(row[key], ref.measures[key])
        assert row["t_ground"] < row["t_face"]  # the leading pads land before the face, then slide into it
