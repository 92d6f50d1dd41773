"""Engines cross-check: ``python -m landsafe.bench engines [--tests 1 2 3 4] [--slopes 0 15 25] [-n 30] [--ladder]``.

Runs the LEM-4C drop tests 1-4 (Table 4-2, ``landsafe.touchdown.validation``) and lunar ensembles
of Table 6-1 touchdowns (flat rigid cases ``LEM-4C-S{slope}-F-R-L``, sampled as the campaigns do,
``landsafe.campaigns.sampling``) on both engines (``touchdown.engine``: compiled, drake) and
prints, per drop test, each engine's outcome and measures; per ensemble, the outcome agreement,
each engine's unstable fraction and median measures, the median and 90th percentile of the
per-sample relative difference |drake - compiled| / |compiled| of peak primary stroke, min d_stab
and min d_gc, and per engine the median CPU time per touchdown (time.process_time; the host is
shared). ``--ladder`` adds issue #17's set-down ladder on a 15 deg slope on both engines. docs/touchdown.md "The Drake engine" quotes its output.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

import numpy as np

from landsafe.bench.validation import SET_DOWN_STARTS
from landsafe.lander import load_lander_spec
from landsafe.touchdown import TouchdownConditions, simulate_touchdown
from landsafe.touchdown.config import TouchdownConfig

LEM4C = Path(__file__).resolve().parents[2] / "config" / "landers" / "lem4c.yaml"
ENGINES = ("compiled", "drake")
KEYS = ("primary_stroke", "stability_distance", "ground_clearance")
_SHOW = (("primary_stroke", 1e3, "s_p [mm]"), ("stability_distance", 1.0, "d_stab [m]"),
         ("ground_clearance", 1.0, "d_gc [m]"), ("max_tilt", 180.0 / math.pi, "tilt [deg]"),
         ("final_drift", 1e3, "drift [mm]"))


def drop_tests(tests, settings: dict[str, TouchdownConfig]) -> list[dict]:
    """Rows (test, engine, status, measures, cpu) of the drop tests on both engines."""
    from landsafe.touchdown.validation import run_drop_test

    spec = load_lander_spec(LEM4C)
    rows = []
    for number in tests:
        for engine in ENGINES:
            c0 = time.process_time()
            res = run_drop_test(spec, number, settings=settings[engine])
            rows.append({"test": number, "engine": engine, "status": res.status, "reason": res.reason,
                         "measures": res.measures, "cpu": time.process_time() - c0})
    return rows


def ensemble(slope: float, n: int, seed: int, settings: dict[str, TouchdownConfig]) -> dict:
    """Both engines over the first ``n`` samples of case LEM-4C-S{slope}-F-R-L."""
    from landsafe.campaigns.config import TABLE_6_1_RANGES
    from landsafe.campaigns.sampling import ranges_si, sample_conditions
    from landsafe.touchdown.terrain import plane_terrain

    spec = load_lander_spec(LEM4C)
    case_id = f"LEM-4C-S{int(round(slope)):02d}-F-R-L"
    # the thesis's shell on Table 6-1's box: the engine comparison's samples, as recorded in docs
    cond = sample_conditions(seed, case_id, list(range(n)), ranges_si(TABLE_6_1_RANGES))
    terrain = plane_terrain(slope)
    out = {"case": case_id, "n": n}
    for engine in ENGINES:
        results, cpus = [], []
        for i in range(n):
            c = TouchdownConditions(**{k: float(cond[k][i]) for k in cond})
            c0 = time.process_time()
            results.append(simulate_touchdown(spec, terrain, c, "R", "L", settings[engine]))
            cpus.append(time.process_time() - c0)
        out[engine] = results
        out[f"{engine}_cpu"] = cpus
    return out


def set_down_ladder(settings: dict[str, TouchdownConfig]) -> list[dict]:
    """LEM-4C aligned with a 15 deg rigid slope (yaw -15 deg: Psi < 0 tilts the thrust axis
    downhill in the thesis's sign convention), mu 0.5, lunar g, 3 s with the rest stop held off,
    for each start of ``SET_DOWN_STARTS``: drift and the horizontal speed at the end."""
    from landsafe.touchdown.terrain import plane_terrain

    spec = load_lander_spec(LEM4C)
    rows = []
    for v, gap in SET_DOWN_STARTS:
        cond = TouchdownConditions(v_vertical=v, yaw=math.radians(-15.0))
        for engine in ENGINES:
            st = settings[engine].model_copy(update={"t_max": 3.0, "rest_hold": 5.0, "initial_gap": gap})
            res = simulate_touchdown(spec, plane_terrain(15.0), cond, "R", "L", st, record=True, mu=0.5)
            ds = res.timeseries
            late = ds.time.values > ds.time.values[-1] - 0.1
            end_speed = float(np.hypot(ds.vx.values[late], ds.vy.values[late]).max())
            rows.append({"v": v, "gap": gap, "engine": engine, "status": res.status,
                         "drift": res.measures["final_drift"], "end_speed": end_speed})
    return rows


def _rel(a: float, b: float) -> float:
    return abs(a - b) / abs(b) if b != 0.0 and math.isfinite(a) and math.isfinite(b) else math.nan


def print_drop_tests(rows: list[dict]) -> None:
    print("drop test | engine | outcome | " + " | ".join(label for _, _, label in _SHOW) + " | CPU [s]")
    for r in rows:
        m = r["measures"]
        vals = " | ".join(f"{m[k] * s:.3g}" for k, s, _ in _SHOW)
        print(f"{r['test']} | {r['engine']} | {r['status']} | {vals} | {r['cpu']:.1f}")


def print_ensemble(e: dict) -> None:
    comp, drake = e["compiled"], e["drake"]
    agree = sum(a.status == b.status for a, b in zip(comp, drake))
    print(f"\n{e['case']} (n = {e['n']}): outcome agreement {agree}/{e['n']}; unstable compiled "
          f"{sum(r.status == 'unstable' for r in comp)}, drake {sum(r.status == 'unstable' for r in drake)}; "
          f"failed compiled {sum(r.status == 'failed' for r in comp)}, drake {sum(r.status == 'failed' for r in drake)}")
    print("measure | median compiled | median drake | median rel. diff | p90 rel. diff | samples > 10 %")
    for key in (*KEYS, "max_tilt", "final_drift"):
        a = np.array([r.measures[key] for r in comp])
        b = np.array([r.measures[key] for r in drake])
        rel = np.array([_rel(y, x) for x, y in zip(a, b)])
        ok = rel[np.isfinite(rel)]
        print(f"{key} | {np.nanmedian(a):.4g} | {np.nanmedian(b):.4g} | "
              f"{np.median(ok) if ok.size else math.nan:.3f} | {np.percentile(ok, 90) if ok.size else math.nan:.3f} | "
              f"{int((ok > 0.1).sum())}/{ok.size}")
    print("median CPU per touchdown [s]: " + ", ".join(f"{eng} {statistics.median(e[f'{eng}_cpu']):.3f}"
                                                     for eng in ENGINES))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m landsafe.bench engines", description=__doc__.split("\n")[0])
    parser.add_argument("--tests", type=int, nargs="*", default=[1, 2, 3, 4], help="drop tests (Table 4-2)")
    parser.add_argument("--slopes", type=float, nargs="*", default=[0.0, 15.0, 25.0], help="ensemble slopes [deg]")
    parser.add_argument("-n", type=int, default=30, help="touchdowns per ensemble")
    parser.add_argument("--seed", type=int, default=20260101, help="campaign seed of the samples")
    parser.add_argument("--t-max", type=float, default=None, help="override touchdown.t_max of the ensembles [s]")
    parser.add_argument("--drake-dt", type=float, default=None, help="override touchdown.drake_time_step [s]")
    parser.add_argument("--ladder", action="store_true", help="also run the 15 deg set-down ladder (issue #17)")
    args = parser.parse_args(argv)
    base = TouchdownConfig()
    extra = {} if args.drake_dt is None else {"drake_time_step": args.drake_dt}
    settings = {eng: base.model_copy(update={"engine": eng, **extra}) for eng in ENGINES}
    if args.tests:
        print_drop_tests(drop_tests(args.tests, settings))
    if args.t_max is not None:
        settings = {k: v.model_copy(update={"t_max": args.t_max}) for k, v in settings.items()}
    for slope in args.slopes:
        print_ensemble(ensemble(slope, args.n, args.seed, settings))
    if args.ladder:
        print("\nset-down ladder, 15 deg, mu 0.5, lunar g, 3 s | engine | drift [mm] | end speed [mm/s]")
        for r in set_down_ladder(settings):
            print(f"v {r['v']} m/s, gap {1e3 * r['gap']:.0f} mm | {r['engine']} | {1e3 * r['drift']:.1f} | "
                  f"{1e3 * r['end_speed']:.2f}")
    return 0
