"""The landing-zone grid of a site and the Fig. 8-14 rows with the configured steps."""

from __future__ import annotations

import numpy as np
import pytest
from affine import Affine

from landsafe.dispersion.config import DispersionConfig
from landsafe.dispersion.encounter import encounter_table
from landsafe.dispersion.initial_dispersion import CellGrid
from landsafe.dispersion.site_dispersion import DispersionResult, encounter_rows, zone_grid


def test_zone_grid_centres_on_the_site_or_the_dtm():
    dem = Affine(2.0, 0.0, 1000.0, 0.0, -2.0, 5000.0)               # 400 x 300 px: x 1000..1600, y 5000..4200
    g = zone_grid(None, 200.0, 10.0, dem, (400, 300))
    assert g == CellGrid.centred((1300.0, 4600.0), (200.0, 200.0), 10.0)
    assert g.shape == (20, 20) and g.x_min == 1200.0 and g.y_max == 4700.0
    h = zone_grid((1100, 4400), 100.0, 25.0, dem, (400, 300))
    assert h.shape == (4, 4) and (h.x_min, h.y_max, h.cell_size) == (1050.0, 4450.0, 25.0)


def test_encounter_rows_use_the_configured_steps():
    cfg = DispersionConfig(encounter={"slope_step": 2.0, "roughness_step": 0.25, "illumination_step": 50.0})
    grid = CellGrid.centred((0.0, 0.0), (20.0, 10.0), 10.0)
    p0, p1 = np.array([[0.6, 0.4]]), np.array([[0.9, 0.1]])
    maps = {"slope": np.array([[1.0, 5.0]]), "roughness": np.array([[0.1, 0.6]]),
            "illumination": np.array([[190.0, 10.0]])}
    res = DispersionResult(grid, p0, p1, np.ones((1, 2)), 0.1, (1.0, 1.0, 1.0), 1.0)
    rows = encounter_rows(cfg, res, maps)
    assert rows == encounter_table(p0, p1, maps, {"slope": 2.0, "roughness": 0.25, "illumination": 50.0})
    slope = [r["threshold"] for r in rows if r["quantity"] == "slope"]
    rough = [r["threshold"] for r in rows if r["quantity"] == "roughness"]
    ill = [r for r in rows if r["quantity"] == "illumination"]
    assert slope == [0.0, 2.0, 4.0, 6.0] and rough == [0.0, 0.25, 0.5, 0.75] and len(ill) == 5
    assert ill[1]["p_without_hda"] == pytest.approx(0.4) and ill[1]["p_with_hda"] == pytest.approx(0.1)
