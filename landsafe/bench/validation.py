"""Sensitivity studies of the touchdown readings: ``python -m landsafe.bench validation ...``.

``--contact``   the LEM-4C drop tests 1-3 over pad-contact damping ratio x stiffness, each with the
                contact mode resolved (dt = 0.5 / sqrt(k / m_lower), at most the default step):
                peak primary stroke, secondary compression, min d_stab and the outcome
                (docs/touchdown.md, convergence section; about 40 s).
``--obstacle``  drop tests 1-3 with the obstacle face moved by a gap from the leading pad rims at
                t = 0: when the leading pads reach the ground and the face, and the outcome
                (docs/touchdown.md, validation section).
``--pivot [-n N]``  the pivot-energy diagnostic (``landsafe.touchdown.validation.pivot_energy``) per
                run: drop tests 1-4, then N Table 6-1 lunar touchdowns of the LEM-4C per slope
                (15 / 20 / 25 deg): angular momentum about the leading-pad line (and its body-spin
                part), the tipping barrier, E_rot / E_b and the run's outcome.
``--friction SPEC [-n N]``  N Table 6-1 lunar touchdowns of SPEC on rigid planes (0 and 15 deg)
                per pad friction coefficient: quantiles of the secondary tension stroke
                (docs/lander.md, RLL).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from landsafe.bench.touchdown import LEM4C, sample_conditions
from landsafe.lander import load_lander_spec
from landsafe.touchdown import simulate_touchdown
from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.plant import build_model
from landsafe.touchdown.terrain import Obstacle, Terrain, plane_terrain
from landsafe.touchdown.validation.drop_tests import DROP_TESTS, drop_test_setup
from landsafe.touchdown.validation.pivot_energy import pivot_energy

CONTACT_GRID = {0.0: (5e8, 2e9, 1e10), 0.1: (5e8, 2e9, 1e10), 0.2: (2e7, 1e8, 5e8, 2e9, 1e10),
                1.0: (2e7, 1e8, 5e8, 2e9, 1e10)}
"""Damping ratio -> contact stiffnesses [N/m] of the sweep (2.4e10 is eq. 3.2's Hertz value)."""
GAPS = (0.1, 0.0, -0.04, -0.07, -0.1, -0.15)
"""Obstacle-face offsets [m] of the sweep (+0.1 is the default reading)."""


def _drop(spec, number, settings, gap=None, record=False):
    terrain, cond, mu = drop_test_setup(spec, DROP_TESTS[number], ValidationConfig())
    default_gap = ValidationConfig().obstacle_gap
    if gap is not None and gap != default_gap:  # the config keeps gaps >= 0: shift the face instead
        terrain = Terrain(slope=terrain.slope, obstacle=Obstacle(distance=terrain.obstacle.distance - default_gap + gap,
                                                                  height=terrain.obstacle.height))
    return simulate_touchdown(spec, terrain, cond, "R", "E", settings=settings, mu=mu, record=record)


def contact_sweep() -> list[dict]:
    spec = load_lander_spec(LEM4C)
    lower_mass = build_model(spec).lower_mass
    rows = []
    for zeta, stiffnesses in CONTACT_GRID.items():
        for k in stiffnesses:
            dt = min(TouchdownConfig().dt, 0.5 / math.sqrt(k / lower_mass))
            settings = TouchdownConfig(t_max=1.5, dt=dt, contact_stiffness=k, contact_damping_ratio=zeta)
            for number in (1, 2, 3):
                res = _drop(spec, number, settings)
                rows.append({"zeta": zeta, "k": k, "dt": dt, "test": number, "status": res.status, **res.measures})
    return rows


def obstacle_sweep() -> list[dict]:
    spec = load_lander_spec(LEM4C)
    settings = TouchdownConfig(t_max=1.5, record_every=1)
    rows = []
    for gap in GAPS:
        for number in (1, 2, 3):
            res = _drop(spec, number, settings, gap=gap, record=True)
            ds = res.timeseries
            lead = [1, 2] if number != 3 else [1]
            ground = ds.pad_normal_force.sel(leg=lead).max("leg").values > 0.0
            face = ds.obstacle_force.sel(leg=lead).max("leg").values > 0.0
            t = ds.time.values
            rows.append({"gap": gap, "test": number, "status": res.status,
                         "t_ground": float(t[ground.argmax()]) if ground.any() else math.nan,
                         "t_face": float(t[face.argmax()]) if face.any() else math.nan, **res.measures})
    return rows


def friction_sweep(spec_path: str, n: int, coefficients=(0.5, 0.7, 1.0)) -> list[dict]:
    spec = load_lander_spec(spec_path)
    conditions = sample_conditions(n, seed=3)
    rows = []
    for slope in (0.0, 15.0):
        for mu in coefficients:
            tension = np.array([simulate_touchdown(spec, plane_terrain(slope), c, "R", "L", mu=mu)
                                .measures["secondary_tension"] for c in conditions])
            rows.append({"slope_deg": slope, "mu": mu, "n": n, "q50": float(np.nanmedian(tension)),
                         "q90": float(np.nanquantile(tension, 0.9)), "max": float(np.nanmax(tension)),
                         "p_limit": float(np.mean(tension > spec.limits.secondary_tension))})
    return rows


PIVOT_SLOPES = (15.0, 20.0, 25.0)
"""deg: slopes of the lunar part of the pivot-energy table (thesis Table 6-3: P_instable 0.36 / 0.75 / 0.96)."""


def pivot_table(n: int) -> list[dict]:
    """Pivot-energy diagnostic and outcome per drop test and per lunar sample (module docstring)."""
    spec = load_lander_spec(LEM4C)
    cfg = ValidationConfig()
    runs = []
    for number in DROP_TESTS:
        terrain, cond, mu = drop_test_setup(spec, DROP_TESTS[number], cfg)
        runs.append((f"drop test {number}", terrain, cond, "E", mu, TouchdownConfig(t_max=cfg.t_max)))
    for slope in PIVOT_SLOPES:
        for k, cond in enumerate(sample_conditions(n, seed=5)):
            runs.append((f"lunar {slope:.0f} deg #{k}", plane_terrain(slope), cond, "L", None, TouchdownConfig()))
    rows = []
    for label, terrain, cond, gravity, mu, settings in runs:
        piv = pivot_energy(spec, terrain, cond, "R", gravity, settings, mu)
        res = simulate_touchdown(spec, terrain, cond, "R", gravity, settings=settings, mu=mu)
        rows.append({"run": label, "status": res.status, "min_d_stab": res.measures["stability_distance"],
                     "pivot": piv})
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m landsafe.bench validation", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--contact", action="store_true", help="pad-contact damping x stiffness sweep")
    group.add_argument("--obstacle", action="store_true", help="obstacle-face position sweep")
    group.add_argument("--pivot", action="store_true", help="pivot-energy diagnostic per run")
    group.add_argument("--friction", metavar="SPEC", help="secondary tension vs pad friction for a lander spec")
    parser.add_argument("-n", type=int, default=60, help="with --friction: touchdowns per case (default 60); with --pivot: lunar "
                                                         "touchdowns per slope (default 60)")
    args = parser.parse_args(argv)
    if args.contact:
        for r in contact_sweep():
            print(f"damping {r['zeta']:.1f}  k {r['k']:.0e} N/m  dt {r['dt']:.1e} s  test {r['test']}: {r['status']:8s} "
                  f"s_p {1e3 * r['primary_stroke']:5.1f} mm  s_sc {1e3 * r['secondary_compression']:5.0f} mm  "
                  f"min d_stab {r['stability_distance']:.3f} m", flush=True)
    elif args.obstacle:
        for r in obstacle_sweep():
            print(f"gap {r['gap']:+.2f} m  test {r['test']}: {r['status']:8s} leading pads on ground {r['t_ground']:.2f} s, "
                  f"on face {r['t_face']:.2f} s;  min d_stab {r['stability_distance']:.2f} m  max tilt "
                  f"{math.degrees(r['max_tilt']):.1f} deg  s_p {1e3 * r['primary_stroke']:.0f} mm", flush=True)
    elif args.pivot:
        for r in pivot_table(args.n):
            p = r["pivot"]
            head = f"{r['run']:18s} {r['status']:8s} min d_stab {r['min_d_stab']:6.3f} m"
            if p is None:
                print(f"{head}  leading pads never touch", flush=True)
                continue
            print(f"{head}  leading contact {p.time:.3f} s, line {p.edge[0]}-{p.edge[1]}: L_e {p.angular_momentum:7.1f} "
                  f"N m s (spin {p.spin:7.1f}), I_e {p.inertia:.0f} kg m2, E_rot {p.rotational_energy:6.1f} J, "
                  f"E_b {p.barrier:6.1f} J, E_rot/E_b {p.ratio:+.3f}", flush=True)
    else:
        for r in friction_sweep(args.friction, args.n):
            print(f"slope {r['slope_deg']:4.1f} deg  mu {r['mu']:.1f}  n={r['n']}: secondary tension median "
                  f"{1e3 * r['q50']:.1f} mm, 90 % {1e3 * r['q90']:.1f} mm, max {1e3 * r['max']:.1f} mm; "
                  f"beyond the limit {100 * r['p_limit']:.1f} %", flush=True)
    return 0
