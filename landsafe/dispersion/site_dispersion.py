"""The dispersion stage for one site: P0 (eq. 8.8), the HDA gates (eq. 8.9, A5 eq. 7), encounters.

Inputs are the hazard maps already resampled to the landing-zone cell grid
(:func:`landsafe.dispersion.hazard_maps.resample_to_cells`); the output is everything the
``dispersion`` rule writes.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from landsafe.dispersion.adjacency import adjacency_radius
from landsafe.dispersion.config import DispersionConfig
from landsafe.dispersion.encounter import encounter_table, exceedance
from landsafe.dispersion.initial_dispersion import CellGrid, initial_dispersion, mass_inside
from landsafe.dispersion.score import score, score_divisors, score_error
from landsafe.dispersion.transition_matrix import gate_transition_matrix, propagate
from landsafe.raster import zone_centre

MAP_NAMES = ("slope", "roughness", "illumination")


def zone_grid(center: tuple[float, float] | None, size: float, cell_size: float, dem_transform,
              dem_shape: tuple[int, int]) -> CellGrid:
    """The landing-zone grid: ``size`` x ``size`` m around ``center`` (None = the DTM's centre)."""
    return CellGrid.centred(zone_centre(dem_transform, dem_shape, center), (size, size), cell_size)


@dataclass
class DispersionResult:
    grid: CellGrid
    p0: np.ndarray                      # (rows, cols), eq. 8.8
    p1: np.ndarray                      # (rows, cols), after the last gate
    scores: np.ndarray                  # (rows, cols), eq. 8.10
    eps: float                          # score error half-width
    divisors: tuple[float, float, float]  # d_k of eq. 8.10 (landsafe.dispersion.score)
    mass_inside: float                  # Gaussian mass over the zone, one-rectangle integral
    gates: list[dict] = field(default_factory=list)


def site_dispersion(cfg: DispersionConfig, grid: CellGrid, maps: dict[str, np.ndarray], log=None) -> DispersionResult:
    """P0 and P1 of a landing zone with hazard ``maps`` (slope deg, roughness m, illumination DN)."""
    missing = [m for m in MAP_NAMES if m not in maps]
    if missing:
        raise ValueError(f"site_dispersion: hazard map(s) {missing} missing")
    for name in MAP_NAMES:
        if maps[name].shape != grid.shape:
            raise ValueError(f"hazard map {name!r} has shape {maps[name].shape}, the cell grid {grid.shape}")
    cx, cy = grid.centre
    aim = (cx + cfg.aim_offset[0], cy + cfg.aim_offset[1])
    p0 = initial_dispersion(grid, aim, cfg.along_track_3sigma, cfg.cross_track_3sigma, cfg.ground_track_azimuth)
    inside = mass_inside(grid, aim, cfg.along_track_3sigma, cfg.cross_track_3sigma, cfg.ground_track_azimuth)
    weights = cfg.score_weights.as_tuple()
    errors = (cfg.slope_error, cfg.roughness_error, cfg.illumination_error)
    d = score_divisors(maps["slope"], maps["roughness"], maps["illumination"], weights, errors, cfg.score_normalisation)
    s = score(maps["slope"], maps["roughness"], maps["illumination"], weights, d)
    eps = score_error(weights, errors, d)
    p = p0
    gates = []
    for k, gate in enumerate(cfg.gates):
        radius = adjacency_radius(gate.altitude, gate.lidar_fov, gate.camera_fov, gate.divert_range)
        t_start = time.perf_counter()
        t, stats = gate_transition_matrix(s, grid.cell_size, radius, eps, method=cfg.decision_method,
                                          lambda_break=cfg.lambda_break)
        t_built = time.perf_counter()
        p = propagate(p, [t])
        stats.update(gate=k, adjacency_radius_m=radius)
        if log is not None:  # timings go to the log only: result files stay byte-identical
            log.info("gate %d: radius %.1f m, nnz %d, max lambda %d, built in %.1f s, applied in %.2f s", k, radius,
                     stats["nnz"], stats["max_lambda"], t_built - t_start, time.perf_counter() - t_built)
        gates.append(stats)
        del t
    return DispersionResult(grid=grid, p0=p0, p1=p, scores=s, eps=eps, divisors=d, mass_inside=inside, gates=gates)


def encounter_rows(cfg: DispersionConfig, result: DispersionResult, maps: dict[str, np.ndarray]) -> list[dict]:
    """Fig. 8-14 curves for the three hazard maps."""
    steps = {"slope": cfg.encounter.slope_step, "roughness": cfg.encounter.roughness_step,
             "illumination": cfg.encounter.illumination_step}
    return encounter_table(result.p0, result.p1, {m: maps[m] for m in MAP_NAMES}, steps)


def summary(cfg: DispersionConfig, result: DispersionResult, maps: dict[str, np.ndarray]) -> dict:
    """What summary.json reports: masses, the score error and the quoted encounter values (8.3)."""
    no_data = ~np.isfinite(result.scores)
    q = cfg.encounter
    quoted = {}
    for label, p in (("without_hda", result.p0), ("with_hda", result.p1)):
        quoted[label] = {
            f"p_slope_ge_{q.quoted_slope:g}_deg": float(exceedance(p, maps["slope"], np.array([q.quoted_slope]), ">=")[0]),
            f"p_roughness_ge_{q.quoted_roughness:g}_m": float(
                exceedance(p, maps["roughness"], np.array([q.quoted_roughness]), ">=")[0]),
            f"p_illumination_gt_{q.quoted_illumination:g}_dn": float(
                p[np.isfinite(maps["illumination"])].sum()
                - exceedance(p, maps["illumination"], np.array([q.quoted_illumination]), "<=")[0]),
        }
    return {
        "grid": {"shape": list(result.grid.shape), "cell_size_m": result.grid.cell_size,
                 "x_min_m": result.grid.x_min, "y_max_m": result.grid.y_max, "n_nodes": result.grid.n_nodes},
        "mass_inside_zone": float(result.p0.sum()),
        "mass_inside_zone_analytic": result.mass_inside,
        "mass_outside_zone": float(1.0 - result.p0.sum()),
        "mass_after_hda": float(result.p1.sum()),
        "mass_on_cells_without_data_without_hda": float(result.p0[no_data].sum()),
        "mass_on_cells_without_data_with_hda": float(result.p1[no_data].sum()),
        "score_normalisation": cfg.score_normalisation,
        "score_divisors": {"slope_deg": result.divisors[0], "roughness_m": result.divisors[1],
                           "darkness_dn": result.divisors[2]},
        "score_error_half_width": result.eps,
        "decision_method": cfg.decision_method,
        "gates": result.gates,
        "quoted_encounters": quoted,
    }
