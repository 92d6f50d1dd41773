"""LEM-4C validation stage: eq. 5.1/5.2, Table 5-1 consistency, drop tests of Table 4-2."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from landsafe.touchdown.validation import (consistency_rows, correlation, drop_test_rows, run_drop_test,
                                           score_against_csv, weighted_absolute_error)


def test_correlation_eq_5_1():
    m = np.linspace(0.0, 1.0, 50)
    assert correlation(2.0 * m + 3.0, m) == pytest.approx(1.0)
    assert correlation(-m, m) == pytest.approx(-1.0)
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=200), rng.normal(size=200)
    assert correlation(a, b) == pytest.approx(np.corrcoef(a, b)[0, 1])


def test_weighted_absolute_error_eq_5_2():
    m = np.array([1.0, -2.0, 3.0])
    assert weighted_absolute_error(m + 0.5, m) == pytest.approx(0.5)       # constant offset
    # errors where |m| is large weigh more: only the last sample is off by 1
    assert weighted_absolute_error(np.array([1.0, -2.0, 4.0]), m) == pytest.approx(3.0 / 6.0)


def test_consistency_table_5_1(lem4c):
    rows = {r["property"]: r for r in consistency_rows(lem4c)}
    for key in ("mass", "I_xx", "x_COM", "ground_clearance", "footprint_diameter"):
        assert abs(rows[key]["deviation_from_thesis_model"]) < 0.05, key


@pytest.fixture(scope="module")
def test1(lem4c):
    return run_drop_test(lem4c, 1)


def test_drop_test_1_stable_and_tilts_downhill(test1):
    rows = {r["quantity"]: r for r in drop_test_rows(1, test1)}
    assert test1.status == "stable"
    assert 15.0 < rows["max_tilt"]["ours"] < 25.0            # thesis: 21.2 deg
    assert 70.0 < rows["s_p1"]["ours"] < 120.0               # thesis: 95 mm
    assert rows["time_to_rest"]["ours"] < 1.5                # thesis: 0.68 s


def test_body_rates_and_angles_carry_the_thesis_signs(test1, lem4c):
    """SPEC-INDEX "Sign convention": the 2-2 downhill tilt of test 1 has q ~ r < 0 and
    Theta ~ Psi < 0 (5.2.2: q ~ r ~ -125 deg/s, Psi ~ Theta ~ -15 deg); the trailing-pad impact of
    test 3 gives r ~ -160 deg/s (5.2.4). A mirrored body axis or leg sense flips one of them."""
    ds = test1.timeseries.sel(time=slice(0.02, 0.1))           # after the trailing pads' impact
    q, r = np.degrees(ds.rate_q.values), np.degrees(ds.rate_r.values)
    assert q.max() < -90.0 and r.max() < -90.0
    assert np.allclose(q, r, atol=5.0)                          # the tilt is about one horizontal axis
    end = test1.timeseries.sel(time=0.1, method="nearest")
    assert float(end["pitch"]) < 0.0 and float(end["yaw"]) < 0.0
    ds3 = run_drop_test(lem4c, 3).timeseries.sel(time=slice(0.02, 0.1))
    assert np.degrees(ds3.rate_r.values).min() < -120.0
    assert np.abs(ds3.rate_q.values).max() < 1e-6                # 1-2-1: symmetric about the pitch plane


def test_drop_test_4_rebounds(lem4c):
    res = run_drop_test(lem4c, 4)
    rows = {r["quantity"]: r for r in drop_test_rows(4, res)}
    assert res.status == "stable"
    assert rows["rebound"]["ours"] == 1.0
    assert 8.0 < rows["s_s11_tension"]["ours"] < 16.0        # thesis: 10-14 mm


def test_score_against_measured_csv(test1, tmp_path):
    ds = test1.timeseries
    times = ds.time.values[::10]
    path = tmp_path / "test1.csv"
    with path.open("w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["time", "Psi", "s_p1"])
        for t in times:
            psi = math.degrees(float(ds.yaw.interp(time=t)))
            s_p1 = -1e3 * float(ds.primary_stroke.sel(leg=1).interp(time=t))
            writer.writerow([t, psi + 1.0, s_p1])   # a measurement 1 deg off in Psi, exact in s_p1
    scores = {r["channel"]: r for r in score_against_csv(ds, path)}
    assert scores["Psi"]["rho"] == pytest.approx(1.0)
    assert scores["Psi"]["e_wa"] == pytest.approx(1.0, rel=1e-6)
    assert scores["s_p1"]["e_wa"] == pytest.approx(0.0, abs=1e-9)
