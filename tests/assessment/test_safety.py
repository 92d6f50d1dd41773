"""Eq. 1.3 on synthetic sites: certain failure, hazard-free floor, nodata as unassessed."""

import numpy as np
import pytest
from affine import Affine

from landsafe.assessment.safety import aggregate_to_cells, landing_safety, safety_table

PIX = Affine(2.0, 0.0, 1000.0, 0.0, -2.0, 2000.0)     # 2 m pixels
CELL = Affine(10.0, 0.0, 1000.0, 0.0, -10.0, 2000.0)  # 10 m cells = 5 x 5 pixels


def test_certain_failure_cell_gives_zero_safety():
    pf = np.zeros((20, 20))
    pf[5:10, 10:15] = 1.0                       # cell (1, 2) fails surely
    cells = aggregate_to_cells(pf, PIX, CELL, (4, 4))
    assert cells.p_fail[1, 2] == 1.0 and np.all(cells.assessed == 1.0)
    p_land = np.zeros((4, 4))
    p_land[1, 2] = 1.0
    res = landing_safety(p_land, cells)
    assert res.p_safe == 0.0 and res.p_fail == 1.0 and res.p_nodata == 0.0 and res.p_outside == 0.0


def test_hazard_free_site_is_one_minus_floor():
    floor = 5.4e-5
    cells = aggregate_to_cells(np.full((20, 20), floor), PIX, CELL, (4, 4))
    rng = np.random.default_rng(0)
    p_land = rng.random((4, 4))
    p_land /= p_land.sum()
    res = landing_safety(p_land, cells)
    assert res.p_safe == pytest.approx(1 - floor, abs=1e-12)
    assert res.p_fail == pytest.approx(floor, abs=1e-12)


def test_nodata_never_safe():
    pf = np.zeros((20, 20))
    pf[0:5, 0:5] = np.nan                 # cell (0, 0) all nodata
    pf[0:5, 5:10][0, :] = np.nan          # cell (0, 1): 5 of 25 pixels nodata
    cells = aggregate_to_cells(pf, PIX, CELL, (4, 4))
    assert cells.assessed[0, 0] == 0.0 and np.isnan(cells.p_fail[0, 0])
    assert cells.assessed[0, 1] == pytest.approx(0.8)
    p_land = np.zeros((4, 4))
    p_land[0, 0] = 0.5
    p_land[0, 1] = 0.3
    p_land[3, 3] = 0.1                    # 0.1 lands outside the zone
    res = landing_safety(p_land, cells)
    assert res.p_nodata == pytest.approx(0.5 + 0.3 * 0.2)
    assert res.p_outside == pytest.approx(0.1)
    assert res.p_safe == pytest.approx(0.3 * 0.8 + 0.1)
    assert res.p_safe + res.p_fail + res.p_nodata + res.p_outside == pytest.approx(1.0)
    assert res.p_safe_if_unassessed_safe == 1.0


def test_cells_outside_dtm_unassessed_and_fine_cells_take_pixel():
    pf = np.arange(16, dtype=float).reshape(4, 4) / 100
    shifted = Affine(10.0, 0.0, 1000.0 - 10.0, 0.0, -10.0, 2000.0)  # first cell column off the DTM
    cells = aggregate_to_cells(pf, PIX, shifted, (1, 2))
    assert cells.assessed[0, 0] == 0.0 and cells.assessed[0, 1] == 1.0
    assert cells.p_fail[0, 1] == pytest.approx(pf.mean())
    far = Affine(10.0, 0.0, 5000.0, 0.0, -10.0, 2000.0)   # grid entirely off the DTM
    off = aggregate_to_cells(pf, PIX, far, (2, 2))
    assert np.all(off.assessed == 0.0) and np.isnan(off.p_fail).all()
    fine = Affine(1.0, 0.0, 1000.0, 0.0, -1.0, 2000.0)   # 1 m cells under 2 m pixels
    c = aggregate_to_cells(pf, PIX, fine, (8, 8))
    assert np.allclose(c.p_fail, np.kron(pf, np.ones((2, 2))))


def test_aggregation_is_pixel_mean_and_conserves_expectation():
    rng = np.random.default_rng(3)
    pf = rng.random((20, 20)) * 0.01
    cells = aggregate_to_cells(pf, PIX, CELL, (4, 4))
    assert cells.p_fail[2, 3] == pytest.approx(pf[10:15, 15:20].mean())
    uniform = np.full((4, 4), 1 / 16)
    assert landing_safety(uniform, cells).p_fail == pytest.approx(pf.mean())


def test_bad_dispersion_raises():
    cells = aggregate_to_cells(np.zeros((20, 20)), PIX, CELL, (4, 4))
    with pytest.raises(ValueError, match="differ"):
        landing_safety(np.zeros((3, 3)), cells)
    with pytest.raises(ValueError, match="sum to"):
        landing_safety(np.full((4, 4), 0.1), cells)
    with pytest.raises(ValueError, match=">= 0"):
        landing_safety(np.full((4, 4), -0.01), cells)
    tiny = np.full((4, 4), 1 / 16)
    tiny[0, 0] = -1e-17                                   # round-off is tolerated
    assert landing_safety(tiny, cells).p_safe == pytest.approx(15 / 16)


def test_table_layout():
    cells = aggregate_to_cells(np.zeros((20, 20)), PIX, CELL, (4, 4))
    r = landing_safety(np.full((4, 4), 1 / 16), cells)
    rows = safety_table({"instability": {"p0": r, "p1": r}}, {"instability": "Instability"})
    assert rows[0]["p_safe_p0"] == 1.0 and rows[0]["thesis_p_safe_p0"] == pytest.approx(0.9985)
    assert {"p_nodata_p1", "p_outside_p1", "p_fail_p1"} <= set(rows[0])
