"""Benchmark of the HDA transition matrix: ``python -m landsafe.bench dispersion [options]``.

A 1 x 1 km landing zone, divert range 170 m, gate at 1000 m with a 20 deg LIDAR (176 m
footprint radius, Table 8-7), exact stochastic decisions (A5 eq. 15), Table 8-7 sensor errors,
the default ``per_term`` score normalisation (``--normalisation joint``: eq. 8.10 as printed).
For every cell size
(default 10, 5 and 2.5 m) it builds T, applies it to the Table 8-7 P0 and prints the wall time of
both steps, the CPU time of the process for both (the honest figure on a shared machine), the
peak resident memory of the process, nnz(T) and the largest candidate set
lambda. Each cell size runs in a fresh process (numba compilation excluded: it is warmed up on a
small grid first) so that the peak memory is that of one build.

Terrain (``--terrain``):

* ``lunar`` (default): deterministic correlated random hazard maps with the statistics of the
  lunar south-polar stand-in DTM of ../shared/data (slope median ~4.6 deg, p95 ~11.5 deg;
  roughness median ~0.1 m, p95 ~0.4 m) and low-sun shadows (about 45 % of the zone below 5 DN);
* ``flat``: the hardest case for the exact method - a lit, nearly flat zone (slope 0-3 deg,
  roughness 0-0.05 m, all at 255 DN) where the score error dwarfs the score differences, so
  every one of the ~3600 adjacent cells is a candidate at every node.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import resource
import time

import numpy as np

ZONE = 1000.0  # m


def hazard_maps(n: int, cell: float, terrain: str, seed: int = 20260101) -> dict[str, np.ndarray]:
    """Hazard maps of an n x n zone of ``cell`` m cells (module docstring)."""
    from scipy.ndimage import gaussian_filter

    rng = np.random.default_rng(seed)
    if terrain == "flat":
        return {"slope": rng.uniform(0, 3, (n, n)), "roughness": rng.uniform(0, 0.05, (n, n)),
                "illumination": np.full((n, n), 255.0)}

    def field(scale_m: float) -> np.ndarray:
        f = gaussian_filter(rng.standard_normal((n, n)), scale_m / cell, mode="wrap")
        return (f - f.mean()) / f.std()

    slope = 4.6 * np.exp(0.55 * field(15.0))                     # lognormal: median 4.6, p95 ~11.5 deg
    roughness = 0.11 * np.exp(0.75 * field(10.0))                 # median 0.11, p95 ~0.38 m
    light = field(60.0)
    illumination = np.clip(150.0 + 120.0 * light, 0.0, 255.0)
    illumination[light < -0.1] = 0.0                              # ~45 % in shadow
    return {"slope": slope, "roughness": roughness, "illumination": illumination}


def _one(cell: float, terrain: str, method: str, normalisation: str, divert: float, queue) -> None:
    from landsafe.dispersion.adjacency import adjacency_radius
    from landsafe.dispersion.initial_dispersion import CellGrid, initial_dispersion
    from landsafe.dispersion.score import score, score_divisors, score_error
    from landsafe.dispersion.transition_matrix import gate_transition_matrix, propagate

    w, errors = (0.25, 0.5, 0.25), (2.5, 0.35, 5.0)
    warm = hazard_maps(16, cell, terrain)
    d = score_divisors(warm["slope"], warm["roughness"], warm["illumination"], w, errors, normalisation)
    gate_transition_matrix(score(warm["slope"], warm["roughness"], warm["illumination"], w, d), cell, 30.0,
                           score_error(w, errors, d), method=method)
    n = int(round(ZONE / cell))
    maps = hazard_maps(n, cell, terrain)
    d = score_divisors(maps["slope"], maps["roughness"], maps["illumination"], w, errors, normalisation)
    s = score(maps["slope"], maps["roughness"], maps["illumination"], w, d)
    eps = score_error(w, errors, d)
    radius = adjacency_radius(1000.0, 20.0, 60.0, divert)
    grid = CellGrid.centred((0.0, 0.0), (ZONE, ZONE), cell)
    p0 = initial_dispersion(grid, (0.0, 0.0), 360.0, 240.0, 180.0)
    t0, c0 = time.perf_counter(), time.process_time()
    t, stats = gate_transition_matrix(s, cell, radius, eps, method=method)
    t1, c1 = time.perf_counter(), time.process_time()
    p1 = propagate(p0, [t])
    t2, c2 = time.perf_counter(), time.process_time()
    queue.put({"cell_m": cell, "nodes": n * n, "build_s": t1 - t0, "apply_s": t2 - t1, "cpu_s": c2 - c0,
               "peak_rss_gb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024 ** 2,
               "nnz": stats["nnz"], "max_lambda": stats["max_lambda"], "eps": eps,
               "mass_error": abs(p1.sum() - p0.sum()), "col_sum_error": stats["max_column_sum_error"]})


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m landsafe.bench dispersion", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cells", type=float, nargs="+", default=[10.0, 5.0, 2.5], help="cell sizes, m")
    parser.add_argument("--terrain", choices=("lunar", "flat"), default="lunar")
    parser.add_argument("--method", choices=("exact", "greedy"), default="exact")
    parser.add_argument("--normalisation", choices=("joint", "per_term"), default="per_term",
                        help="score normalisation of eq. 8.10 (docs/dispersion.md)")
    parser.add_argument("--divert", type=float, default=170.0, help="divert range, m")
    args = parser.parse_args(argv)
    ctx = mp.get_context("spawn")
    print(f"HDA transition matrix, 1 x 1 km zone, divert {args.divert:g} m, FOV radius 176.3 m, "
          f"{args.method} decisions, {args.normalisation} score, {args.terrain} terrain, one core")
    print(f"{'cell m':>7} {'nodes':>8} {'build s':>8} {'apply s':>8} {'cpu s':>8} {'peak GB':>8} {'nnz':>11} "
          f"{'nnz/col':>8} {'max lam':>8} {'mass err':>9}")
    for cell in args.cells:
        queue = ctx.Queue()
        proc = ctx.Process(target=_one, args=(cell, args.terrain, args.method, args.normalisation, args.divert, queue))
        proc.start()
        r = queue.get()
        proc.join()
        print(f"{r['cell_m']:7.2f} {r['nodes']:8d} {r['build_s']:8.2f} {r['apply_s']:8.3f} {r['cpu_s']:8.2f} {r['peak_rss_gb']:8.2f} "
              f"{r['nnz']:11d} {r['nnz'] / r['nodes']:8.1f} {r['max_lambda']:8d} {r['mass_error']:9.1e}", flush=True)
    return 0
