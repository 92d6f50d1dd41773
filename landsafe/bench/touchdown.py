"""Touchdown benchmark: ``python -m landsafe.bench touchdown [-n N] [--dt DT] [--drake N] [--convergence]``.

Runs N touchdowns of LEM-4C in lunar gravity on flat rigid ground, on a 15 deg rigid slope and
on flat lunar regolith (Table 6-1 ranges, fixed seed) and prints, per terrain, the median wall
time per touchdown and per simulated second (one core; the plant is built once and reused), and
the process CPU time (the wall figure includes waiting for the CPU on a shared machine);
``--drake N`` adds the same figures for the first N samples of the rigid cases on the Drake
engine (``touchdown.engine: drake``, docs/touchdown.md "The Drake engine").
``--convergence`` prints the time-step study of docs/touchdown.md: the validation drop tests 1
and 3 and a lunar sample at dt, dt/2, dt/4 with the relative change of peak primary stroke,
minimum stability distance and minimum ground clearance; ``--ensemble N`` adds the same halving
over N Table 6-1 samples on flat ground and a 15 deg slope (per-sample changes and the change of
the ensemble's quantiles, which is what the statistics stage reads).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

import numpy as np

from landsafe.lander import load_lander_spec
from landsafe.touchdown import TouchdownConditions, simulate_touchdown
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.terrain import plane_terrain

LEM4C = Path(__file__).resolve().parents[2] / "config" / "landers" / "lem4c.yaml"
CASES = (("flat rigid", 0.0, "R"), ("15 deg slope rigid", 15.0, "R"), ("flat regolith", 0.0, "S"))
CONVERGENCE_KEYS = ("primary_stroke", "stability_distance", "ground_clearance")


def sample_conditions(n: int, seed: int = 1) -> list[TouchdownConditions]:
    """Uniform samples over the pre-processing ranges of Table 6-1."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        out.append(TouchdownConditions(
            v_vertical=rng.uniform(1.0, 3.0), v_horizontal=rng.uniform(0.0, 1.5),
            azimuth=rng.uniform(-math.pi, math.pi), roll=rng.uniform(-math.pi, math.pi),
            pitch=math.radians(rng.uniform(-5, 5)), yaw=math.radians(rng.uniform(-5, 5))))
    return out


def run_speed(n: int, settings: TouchdownConfig) -> list[dict]:
    spec = load_lander_spec(LEM4C)
    simulate_touchdown(spec, plane_terrain(0.0), TouchdownConditions(v_vertical=2.0), "R", "L", settings)  # warm-up
    rows = []
    for name, slope, soil in CASES:
        if settings.engine == "drake" and soil != "R":
            continue  # the Drake engine models rigid ground only
        terrain = plane_terrain(slope)
        walls, per_sim_s, cpus, cpu_per_sim_s, sim_s, statuses = [], [], [], [], [], []
        for cond in sample_conditions(n):
            t0, c0 = time.perf_counter(), time.process_time()
            res = simulate_touchdown(spec, terrain, cond, soil, "L", settings)
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            walls.append(wall)
            cpus.append(cpu)
            sim_s.append(res.simulated_time)
            per_sim_s.append(wall / max(res.simulated_time, 1e-9))
            cpu_per_sim_s.append(cpu / max(res.simulated_time, 1e-9))
            statuses.append(res.status)
        rows.append({"case": name, "engine": settings.engine, "n": n, "median_wall_s": statistics.median(walls),
                     "median_wall_per_sim_s": statistics.median(per_sim_s),
                     "median_cpu_s": statistics.median(cpus), "median_cpu_per_sim_s": statistics.median(cpu_per_sim_s),
                     "median_sim_s": statistics.median(sim_s),
                     "stable": statuses.count("stable"), "unstable": statuses.count("unstable"),
                     "failed": statuses.count("failed")})
    return rows


def run_convergence(dt: float) -> list[dict]:
    from landsafe.touchdown.validation import run_drop_test

    spec = load_lander_spec(LEM4C)
    lunar = sample_conditions(1, seed=3)[0]
    rows = []
    for label in ("drop test 1", "drop test 3", "lunar 10 deg sample"):
        previous = None
        for k in range(3):
            step = dt / 2 ** k
            settings = TouchdownConfig(dt=step)
            if label.startswith("drop"):
                res = run_drop_test(spec, int(label[-1]), settings=settings)
            else:
                res = simulate_touchdown(spec, plane_terrain(10.0), lunar, "R", "L", settings)
            row = {"case": label, "dt": step, **{key: res.measures[key] for key in CONVERGENCE_KEYS}}
            if previous is not None:
                for key in CONVERGENCE_KEYS:
                    row[f"change_{key}"] = abs(row[key] - previous[key]) / max(abs(previous[key]), 1e-9)
            rows.append(row)
            previous = row
    return rows


def run_ensemble_convergence(dt: float, n: int, slope_deg: float = 15.0) -> list[dict]:
    """Halving dt over N Table 6-1 samples (lunar, rigid slope): per measure, the median of the
    per-sample relative changes and the relative change of the ensemble's 5/50/95 % quantiles
    (what an ECDF at a limit of function sees, eq. 6.9)."""
    spec = load_lander_spec(LEM4C)
    terrain = plane_terrain(slope_deg)
    runs = {step: [simulate_touchdown(spec, terrain, cond, "R", "L", TouchdownConfig(dt=step)).measures
                   for cond in sample_conditions(n, seed=5)] for step in (dt, dt / 2)}
    rows = []
    for key in CONVERGENCE_KEYS:
        coarse = np.array([m[key] for m in runs[dt]])
        fine = np.array([m[key] for m in runs[dt / 2]])
        per_sample = np.abs(coarse - fine) / np.maximum(np.abs(fine), 1e-9)
        q_c, q_f = np.nanquantile(coarse, [0.05, 0.5, 0.95]), np.nanquantile(fine, [0.05, 0.5, 0.95])
        rows.append({"measure": key, "slope_deg": slope_deg, "n": n, "dt": dt,
                     "median_change": float(np.nanmedian(per_sample)), "max_change": float(np.nanmax(per_sample)),
                     "quantile_change": [float(abs(a - b) / max(abs(b), 1e-9)) for a, b in zip(q_c, q_f)]})
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m landsafe.bench touchdown", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-n", type=int, default=20, help="touchdowns per case (default 20)")
    parser.add_argument("--dt", type=float, default=TouchdownConfig().dt, help="time step [s]")
    parser.add_argument("--convergence", action="store_true", help="print the time-step study instead")
    parser.add_argument("--ensemble", type=int, default=0, metavar="N",
                        help="with --convergence: also halve dt over N Table 6-1 samples on 0 and 15 deg")
    parser.add_argument("--drake", type=int, default=3, metavar="N",
                        help="also time the first N touchdowns of each rigid case on the Drake engine "
                             "(touchdown.engine: drake; ~10-30 s CPU each; 0 = off; default 3)")
    args = parser.parse_args(argv)
    if args.convergence:
        for row in run_convergence(args.dt):
            changes = " ".join(f"{k[7:]}={100 * v:.1f}%" for k, v in row.items() if k.startswith("change_"))
            print(f"{row['case']:22s} dt={row['dt']:.2e} s  s_p={1e3 * row['primary_stroke']:.1f} mm  "
                  f"d_stab={row['stability_distance']:.4f} m  d_gc={row['ground_clearance']:.4f} m  {changes}")
        for slope in (0.0, 15.0) if args.ensemble else ():
            for row in run_ensemble_convergence(args.dt, args.ensemble, slope):
                quantiles = " / ".join(f"{100 * v:.1f}" for v in row["quantile_change"])
                print(f"ensemble {slope:4.1f} deg n={row['n']} {row['measure']:18s} dt={row['dt']:.2e} -> dt/2: "
                      f"per sample median {100 * row['median_change']:.1f} % (max {100 * row['max_change']:.1f} %), "
                      f"5/50/95 % quantiles {quantiles} %")
        return 0
    settings = TouchdownConfig(dt=args.dt)
    rows = run_speed(args.n, settings)
    if args.drake > 0:
        rows += run_speed(args.drake, settings.model_copy(update={"engine": "drake"}))
    for row in rows:
        print(f"{row['case']:20s} {row['engine']:8s} n={row['n']}  median per touchdown: wall {row['median_wall_s']:.3f} s, "
              f"CPU {row['median_cpu_s']:.3f} s, simulated {row['median_sim_s']:.2f} s;  per simulated second: "
              f"wall {row['median_wall_per_sim_s']:.3f} s, CPU {row['median_cpu_per_sim_s']:.3f} s  "
              f"(stable {row['stable']}, unstable {row['unstable']}, failed {row['failed']})")
    return 0
