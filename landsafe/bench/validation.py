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
``--calibrate``  joint sweep of the open readings against drop tests 1-4 (issue #17): pad-rock
                contact damping ratio, pad mass, obstacle face position and height, ramp
                friction, bending-rod yield forces; a set is admissible when test 1 is stable,
                test 2 unstable, test 3 stable, test 4 stable with a rebound and the reported
                peaks are within 20 % (T1 tilt 21.2 deg, s_p1 95 mm; T3 s_p1 140 mm, secondary
                compression 44-80 mm; T4 tension 10-14 mm, s_p1 84 mm). Test 2 is run first and
                the others only where it tips (docs/touchdown.md, calibration section).
                ``near`` / ``high-mu`` name the subsets rerun with ``--engine drake``.
``--set-down``  the set-down ladder (issue #17): LEM-4C aligned with a 15 deg rigid slope, mu 0.5,
                lunar g, 3 s, rest stop held off, from v 0 / gap 0 to 0.5 m/s; per start the
                drift and a per-step account per pad of its downhill displacement while sticking,
                slipping and airborne, its releases, and the lander's energy (kinetic at the
                start vs the potential energy it lost by descending) (docs/touchdown.md, "Open").
``--leading-impact``  drop test 2 under the candidate mechanisms of issue #17 item 3 (legs'
                lateral compliance, honeycomb elastic range, pad mass, contact restitution, ramp
                and strut friction, obstacle face): min d_stab, and every 5 ms from the leading
                pads' contact the angular momentum about their line, its body-spin part and
                E_rot / E_b (docs/touchdown.md, "The leading impact of drop test 2").
``--tipping [--drake-steps {ends,all,none}]``  the tipping-barrier benchmark (issue 21 item 4,
                ``landsafe.touchdown.validation.tipping_barrier``): LEM-4C standing in the 2-2 mode on a
                20 deg rigid slope, spun about its downhill pad line: the analytic critical spin of the
                energy method, its planar-integration check, and the critical spin found by bisection
                on each step of the compliance ladder (locked legs and held pads, then honeycomb,
                bending rods, strut friction, pad contact given back one at a time), compiled engine
                on every step, Drake on the two ends (about 7 min) or ``all`` (about 17 min); then
                the stated model per pad friction (docs/touchdown.md, "Tipping barrier").
``--friction SPEC [-n N]``  N Table 6-1 lunar touchdowns of SPEC on rigid planes (0 and 15 deg)
                per pad friction coefficient: quantiles of the secondary tension stroke
                (docs/lander.md, RLL).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from landsafe.bench.touchdown import LEM4C, sample_conditions
from landsafe.lander import load_lander_spec
from landsafe.touchdown import simulate_touchdown
from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.plant import build_model
from landsafe.touchdown.terrain import Obstacle, Terrain, plane_terrain
from landsafe.touchdown.validation.drop_tests import DROP_TESTS, drop_test_setup
from landsafe.touchdown.validation.pivot_energy import pivot_energy
from landsafe.touchdown.validation.tipping_barrier import planar_critical_spin, tipping_barrier, tipping_table

CONTACT_GRID = {0.0: (5e8, 2e9, 1e10), 0.1: (5e8, 2e9, 1e10), 0.2: (2e7, 1e8, 5e8, 2e9, 1e10),
                1.0: (2e7, 1e8, 5e8, 2e9, 1e10)}
"""Damping ratio -> contact stiffnesses [N/m] of the sweep (2.4e10 is eq. 3.2's Hertz value)."""
GAPS = (0.1, 0.0, -0.04, -0.07, -0.1, -0.15)
"""Obstacle-face offsets [m] of the sweep (+0.1 is the default reading)."""


def _drop(spec, number, settings, gap=None, record=False, cfg=None):
    cfg = cfg or ValidationConfig()
    terrain, cond, mu = drop_test_setup(spec, DROP_TESTS[number], cfg)
    if gap is not None and gap != cfg.obstacle_gap and terrain.obstacle is not None:
        # the config keeps gaps >= 0: shift the face instead
        terrain = Terrain(slope=terrain.slope, obstacle=Obstacle(distance=terrain.obstacle.distance - cfg.obstacle_gap
                                                                  + gap, height=terrain.obstacle.height))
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


CALIBRATION_GRID = {
    "contact_damping_ratio": (0.05, 0.2, 0.5, 1.0),   # pad-rock normal damping (restitution ~0.85 ... 0)
    "pad_mass": (2.7, 5.4),                           # kg (Annex A2: 2.70)
    "gap": (0.1, 0.0, -0.05),                         # m, face from the leading rims at t = 0
    "obstacle_height": (0.1, 0.2),                    # m
    "mu_ramp": (0.2, 0.25, 0.3, 0.4, 0.5, 0.7),
    "rod_yield": (0.9, 1.0, 1.1),                     # x the Table 3-3 yield forces
}
"""The joint sweep of ``--calibrate`` (4 x 2 x 3 x 2 x 6 x 3 = 864 sets)."""
CALIBRATION_REFINED = {
    "contact_damping_ratio": (0.2, 1.0), "pad_mass": (2.7,), "gap": (-0.05, -0.08), "obstacle_height": (0.2,),
    "mu_ramp": (0.25, 0.26, 0.27), "rod_yield": (1.1, 1.2, 1.3),
}
"""``--calibrate refined``: around the sets of the coarse sweep that tip test 2 with the right
outcomes elsewhere, with rod yields beyond the +-10 % read as Table 3-3's fit tolerance."""
CALIBRATION_NEAR = tuple({"contact_damping_ratio": 1.0, "pad_mass": 2.7, "gap": -0.05, "obstacle_height": 0.2,
                          "mu_ramp": mu, "rod_yield": y} for mu, y in ((0.25, 1.3), (0.26, 1.2), (0.26, 1.3)))
"""``--calibrate near``: the three sets of the refined sweep within 20 % on every peak (compiled
engine, docs/touchdown.md), to rerun on the Drake engine."""
CALIBRATION_HIGH_MU = {
    "mu_ramp": (0.3, 0.5), "pad_mass": (2.7, 5.4), "contact_damping_ratio": (0.2, 1.0), "gap": (0.1, 0.0, -0.05),
    "obstacle_height": (0.2,), "rod_yield": (1.0,),
}
"""``--calibrate high-mu``: ramp friction above tan 15 deg over the readings that move test 2's
margin most on the compiled engine (damping, face, pad mass), for the Drake engine's test 2;
ordered so that the sets nearest to tipping on the compiled engine (mu 0.3, 2.7 kg) run first."""
CALIBRATIONS = {"coarse": CALIBRATION_GRID, "refined": CALIBRATION_REFINED, "near": CALIBRATION_NEAR,
                "high-mu": CALIBRATION_HIGH_MU}
TARGETS = {(1, "max_tilt"): (21.2, 21.2), (1, "s_p1"): (95.0, 95.0), (3, "s_p1"): (140.0, 140.0),
           (3, "s_s11_compression"): (44.0, 80.0), (3, "s_s12_compression"): (44.0, 80.0),
           (4, "s_s11_tension"): (10.0, 14.0), (4, "s_s12_tension"): (10.0, 14.0), (4, "s_p1"): (84.0, 84.0)}
"""(test, quantity) -> reported range (thesis 5.2.2-5.2.5, units of ``DROP_TESTS``); admissible within 20 %."""


def _variant(spec, pad_mass: float, rod_yield: float):
    data = spec.model_dump()
    data["leg"]["footpad"]["mass"] = pad_mass
    for key in ("tension_a", "tension_c", "compression_a"):
        data["secondary_absorber"][key] *= rod_yield
    return type(spec).model_validate(data)


def _ours_s_p1(result) -> float:
    return 1e3 * float(result.timeseries.primary_stroke.sel(leg=1).max())


def _calibration_sets(grid: dict | tuple) -> list[dict]:
    """The parameter sets of a named calibration: a grid's product, or an explicit tuple of sets."""
    import itertools

    if isinstance(grid, dict):
        return [dict(zip(grid, values)) for values in itertools.product(*grid.values())]
    return [dict(p) for p in grid]


def calibration_sweep(grid: dict | tuple | None = None, engine: str = "compiled") -> list[dict]:
    """The rows of ``calibration_rows`` as a list."""
    return list(calibration_rows(grid, engine))


def calibration_rows(grid: dict | tuple | None = None, engine: str = "compiled"):
    """Yields the rows of the joint sweep (module docstring) on ``engine`` (``touchdown.engine``): the set, each
    test's outcome and peaks, the largest relative miss of the reported peaks and whether the set is
    admissible. The dt/2 check halves the engine's own step (``dt`` or ``drake_time_step``)."""
    from landsafe.touchdown.validation.drop_tests import drop_test_rows

    base = load_lander_spec(LEM4C)
    step_key = "drake_time_step" if engine == "drake" else "dt"
    for p in _calibration_sets(grid or CALIBRATION_GRID):
        spec = _variant(base, p["pad_mass"], p["rod_yield"])
        settings = TouchdownConfig(t_max=1.5, record_every=1, contact_damping_ratio=p["contact_damping_ratio"],
                                   engine=engine)
        cfg = ValidationConfig(mu_ramp=p["mu_ramp"], obstacle_height=p["obstacle_height"])
        res2 = _drop(spec, 2, settings, gap=p["gap"], record=True, cfg=cfg)
        row = {**p, "T2": res2.status, "T2_min_d_stab": res2.measures["stability_distance"],
               "T2_end": res2.simulated_time}
        if res2.status == "unstable":
            ours = {}
            for number in (1, 3, 4):
                res = _drop(spec, number, settings, gap=p["gap"], record=True, cfg=cfg)
                row[f"T{number}"] = res.status
                for r in drop_test_rows(number, res)[1:]:
                    ours[(number, r["quantity"])] = r["ours"]
            miss = 0.0
            for key, (lo, hi) in TARGETS.items():
                value = ours.get(key, math.nan)
                row[f"T{key[0]}_{key[1]}"] = value
                miss = max(miss, (lo - value) / lo if value < lo else (value - hi) / hi if value > hi else 0.0) \
                    if math.isfinite(value) else math.inf
            row["worst_miss"] = miss
            row["admissible"] = (row["T1"] == "stable" and row["T3"] == "stable" and row["T4"] == "stable"
                                 and ours.get((4, "rebound")) == 1.0 and miss <= 0.2)
            row["T1_time_to_rest"] = ours.get((1, "time_to_rest"), math.nan)
            if row["admissible"]:  # the campaign-step criterion: < 3 % on the peaks when dt halves
                half = settings.model_copy(update={step_key: getattr(settings, step_key) / 2.0})
                change = 0.0
                for number in (1, 2, 3, 4):
                    fine = _drop(spec, number, half, gap=p["gap"], record=True, cfg=cfg)
                    for r in drop_test_rows(number, fine)[1:]:
                        key = (number, r["quantity"])
                        if key in TARGETS or key == (2, "s_p1"):
                            ref = ours[key] if number != 2 else _ours_s_p1(res2)
                            change = max(change, abs(r["ours"] - ref) / abs(ref))
                row["dt_change"] = change
        else:
            row["admissible"] = False
        yield row


SET_DOWN_STARTS = ((0.0, 0.0), (0.0, 1e-3), (0.05, 1e-3), (0.2, 1e-3), (0.5, 1e-3))
"""(sink speed [m/s], initial gap [m]) of the set-down ladder."""


def set_down_account(slope_deg: float = 15.0, t_max: float = 3.0, settings: TouchdownConfig | None = None) -> list[dict]:
    """Per start of ``SET_DOWN_STARTS``: drift [m], and per pad its downhill displacement [m] while
    sticking (anchor unchanged), slipping (anchor dragged) and airborne (no normal force), the number
    of releases, the kinetic energy at the start and the potential energy lost [J]."""
    from landsafe.touchdown.simulate import TouchdownConditions, _Run
    from landsafe.touchdown.slots import LO_PAD, OUT_LEG, OUT_PER_LEG
    from landsafe.touchdown.soils import GRAVITY

    spec = load_lander_spec(LEM4C)
    model = build_model(spec)
    n = model.n_legs
    slope = math.radians(slope_deg)
    down = np.array([math.cos(slope), 0.0, -math.sin(slope)])  # along the slope, downhill (+x)
    g = GRAVITY["L"]
    rows = []
    for v0, gap in SET_DOWN_STARTS:
        base = settings or TouchdownConfig()
        s = base.model_copy(update={"t_max": t_max, "rest_hold": 2.0 * t_max, "initial_gap": gap})
        run = _Run(model, plane_terrain(slope_deg), TouchdownConditions(v_vertical=v0, yaw=-slope), None, g, s, None)
        x0 = run.x.copy()
        model.plant.SetPositionsAndVelocities(model.context, x0)
        z0 = model.plant.CalcCenterOfMassPositionInWorld(model.context)[2]
        v = x0[model.nq:]
        ke0 = 0.5 * v @ model.plant.CalcMassMatrix(model.context) @ v
        parts = np.zeros((n, 3))  # stick, slip, airborne
        releases = np.zeros(n, dtype=int)
        prev = None
        for _ in range(int(round(t_max / s.dt))):
            on = run.st_anchor[:, 3].copy()
            anchor = run.st_anchor[:, :3].copy()
            run.advance(1)
            pads = run.out[OUT_LEG:].reshape(n, OUT_PER_LEG)[:, LO_PAD:LO_PAD + 3].copy()
            if prev is not None:
                d = (pads - prev) @ down
                for i in range(n):
                    if on[i] and run.st_anchor[i, 3]:
                        parts[i, 1 if np.any(run.st_anchor[i, :3] != anchor[i]) else 0] += d[i]
                    else:
                        parts[i, 2] += d[i]
                    releases[i] += int(on[i] and not run.st_anchor[i, 3])
            prev = pads
        model.plant.SetPositionsAndVelocities(model.context, run.x)
        z1 = model.plant.CalcCenterOfMassPositionInWorld(model.context)[2]
        rows.append({"v": v0, "gap": gap, "drift": float(np.linalg.norm(run.x[4:6] - x0[4:6])), "parts": parts,
                     "releases": releases, "ke0": float(ke0), "pe_lost": float(model.total_mass * g * (z0 - z1))})
    return rows


LEADING_IMPACT_CASES = (
    ("defaults", (), {}, {}, None, 2.7),
    ("legs laterally 10x stiffer (bending rods k_ss x 10)", (("br_a", 0, 10.0),), {}, {}, None, 2.7),
    ("legs laterally 10x softer (k_ss / 10)", (("br_a", 0, 0.1),), {}, {}, None, 2.7),
    ("honeycomb elastic range 5x softer (k_ps / 5)", (("hc_a", 0, 0.2),), {}, {}, None, 2.7),
    ("pad mass x 2 (5.4 kg lumped in the lower tube)", (), {}, {}, None, 5.4),
    ("contact nearly elastic (damping ratio 0.05)", (), {"contact_damping_ratio": 0.05}, {}, None, 2.7),
    ("contact critically damped (ratio 1.0)", (), {"contact_damping_ratio": 1.0}, {}, None, 2.7),
    ("ramp friction 0.3", (), {}, {"mu_ramp": 0.3}, None, 2.7),
    ("ramp friction 1.0", (), {}, {"mu_ramp": 1.0}, None, 2.7),
    ("no strut friction (eq. 3.8 off)", (), {"strut_friction": False}, {}, None, 2.7),
    ("face where the leading pads land (gap -0.05 m)", (), {}, {}, -0.05, 2.7),
    ("face 0.1 m tall", (), {}, {"obstacle_height": 0.1}, None, 2.7),
)
"""(label, scaled kernel parameters (array, index, factor), TouchdownConfig keys, ValidationConfig keys,
face gap [m], pad mass [kg]) of ``--leading-impact``."""


def leading_impact(number: int = 2) -> list[dict]:
    """Per case of ``LEADING_IMPACT_CASES``: outcome, min d_stab, leading-contact time, L_e and
    E_rot / E_b at it, the body spin 40 ms later and the largest E_rot / E_b after it."""
    from landsafe.touchdown.simulate import STEP_AT_REST, STEP_OK, STEP_UNSTABLE, _Run
    from landsafe.touchdown.slots import LO_F_N, LO_PAD, OUT_LEG, OUT_PER_LEG, T_DSTAB
    from landsafe.touchdown.validation.pivot_energy import line_energy

    base = load_lander_spec(LEM4C)
    rows = []
    for label, scaled, settings_keys, cfg_keys, gap, pad_mass in LEADING_IMPACT_CASES:
        spec = _variant(base, pad_mass, 1.0)
        cfg = ValidationConfig(**cfg_keys)
        terrain, cond, mu = drop_test_setup(spec, DROP_TESTS[number], cfg)
        if gap is not None:
            terrain = Terrain(slope=terrain.slope, obstacle=Obstacle(
                distance=terrain.obstacle.distance - cfg.obstacle_gap + gap, height=terrain.obstacle.height))
        model = build_model(spec)
        plant, ctx = model.plant, model.context
        settings = TouchdownConfig(t_max=cfg.t_max, **settings_keys)
        g = 9.81 if cfg.gravity == "E" else 1.62
        run = _Run(model, terrain, cond, None, g, settings, mu)
        for array, index, factor in scaled:
            getattr(run, array)[index] *= factor
        n = model.n_legs
        lead = None
        row = {"case": label, "status": "stable", "ratio_max": -math.inf}
        for k in range(int(round(cfg.t_max / settings.dt))):
            before = run.x.copy()
            code, _ = run.advance(1)
            legs = run.out[OUT_LEG:].reshape(n, OUT_PER_LEG)
            if code != STEP_OK:
                row["status"] = "unstable" if code == STEP_UNSTABLE else "stable" if code == STEP_AT_REST else "failed"
                break
            if lead is None and (legs[0, LO_F_N] > 0.0 or legs[1, LO_F_N] > 0.0):
                lead = k
            if lead is not None and (k - lead) % 10 == 0:
                pads = legs[:, LO_PAD:LO_PAD + 3]
                plant.SetPositionsAndVelocities(ctx, before)
                l_e, spin, _, e_rot, barrier = line_energy(plant, ctx, pads[0], pads[1], g, pads.mean(axis=0))
                ratio = math.copysign(e_rot / barrier, l_e)
                if k == lead:
                    row.update(t_lead=k * settings.dt, l_e=l_e, ratio_lead=ratio)
                if k - lead == 80:
                    row["spin_after"] = spin
                row["ratio_max"] = max(row["ratio_max"], ratio)
        row["min_d_stab"] = run.track[T_DSTAB]
        rows.append(row)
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


def print_tipping(drake_steps: str) -> None:
    """The tipping-barrier benchmark's figures and table (module docstring)."""
    spec = load_lander_spec(LEM4C)
    b = tipping_barrier(spec)
    print(f"LEM-4C, 2-2 mode on a {math.degrees(b.slope):.0f} deg slope, g {b.gravity} m/s2: m {b.mass:.2f} kg, "
          f"rho {b.rho:.4f} m, COM {b.height:.4f} m above the pad line, dh {b.rise:.4f} m, I_L {b.inertia:.2f} kg m2, "
          f"E_b {b.barrier:.1f} J")
    print(f"omega_c = sqrt(2 m g dh / I_L) = {b.omega_c:.4f} rad/s (L_c = I_L omega_c = {b.angular_momentum:.0f} N m s); "
          f"planar pivot integration {planar_critical_spin(b):.4f} rad/s", flush=True)

    def cell(c):
        return (f"{c.omega:.4f} ({c.omega / b.omega_c:.3f}) | {1e3 * c.pad_slide:.3f} | {1e3 * c.pad_normal:.3f} | "
                f"{1e3 * c.max_stroke:.2f}" + (f" ({c.undecided} of {c.runs} runs undecided)" if c.undecided else ""))

    print("| step | compiled omega_crit [rad/s] (/ omega_c) | pad slide [mm] | pad normal [mm] | max stroke [mm] | "
          "Drake omega_crit [rad/s] (/ omega_c) | pad slide [mm] | pad normal [mm] | max stroke [mm] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in tipping_table(spec, drake_steps):
        drake = cell(r["drake"]) if "drake" in r else " | | | "
        print(f"| {r['step']} | {cell(r['compiled'])} | {drake} |", flush=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m landsafe.bench validation", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--contact", action="store_true", help="pad-contact damping x stiffness sweep")
    group.add_argument("--obstacle", action="store_true", help="obstacle-face position sweep")
    group.add_argument("--calibrate", nargs="?", const="coarse", choices=tuple(CALIBRATIONS),
                       help="joint sweep of the readings vs drop tests 1-4 (coarse: CALIBRATION_GRID, 864 sets, "
                            "about 5 min; refined: CALIBRATION_REFINED; near: CALIBRATION_NEAR; high-mu: "
                            "CALIBRATION_HIGH_MU)")
    group.add_argument("--set-down", action="store_true", help="set-down ladder with its per-step account")
    group.add_argument("--leading-impact", action="store_true", help="drop test 2's leading impact per candidate")
    group.add_argument("--pivot", action="store_true", help="pivot-energy diagnostic per run")
    group.add_argument("--tipping", action="store_true", help="tipping-barrier benchmark: critical spin per compliance step")
    group.add_argument("--friction", metavar="SPEC", help="secondary tension vs pad friction for a lander spec")
    parser.add_argument("-n", type=int, default=60, help="with --friction: touchdowns per case (default 60); with --pivot: lunar "
                                                         "touchdowns per slope (default 60)")
    parser.add_argument("--engine", choices=("compiled", "drake"), default="compiled",
                        help="with --calibrate: touchdown engine of the drop tests (drake: 10-20 s CPU per test)")
    parser.add_argument("--drake-steps", choices=("ends", "all", "none"), default="ends",
                        help="with --tipping: compliance steps also run on the Drake engine (default: the locked "
                             "and the stated model)")
    args = parser.parse_args(argv)
    if args.tipping:
        print_tipping(args.drake_steps)
    elif args.contact:
        for r in contact_sweep():
            print(f"damping {r['zeta']:.1f}  k {r['k']:.0e} N/m  dt {r['dt']:.1e} s  test {r['test']}: {r['status']:8s} "
                  f"s_p {1e3 * r['primary_stroke']:5.1f} mm  s_sc {1e3 * r['secondary_compression']:5.0f} mm  "
                  f"min d_stab {r['stability_distance']:.3f} m", flush=True)
    elif args.obstacle:
        for r in obstacle_sweep():
            print(f"gap {r['gap']:+.2f} m  test {r['test']}: {r['status']:8s} leading pads on ground {r['t_ground']:.2f} s, "
                  f"on face {r['t_face']:.2f} s;  min d_stab {r['stability_distance']:.2f} m  max tilt "
                  f"{math.degrees(r['max_tilt']):.1f} deg  s_p {1e3 * r['primary_stroke']:.0f} mm", flush=True)
    elif args.calibrate is not None:
        rows, cpu = [], time.process_time()
        for r in calibration_rows(CALIBRATIONS[args.calibrate], args.engine):
            rows.append(r)
            head = "  ".join(f"{k} {r[k]:g}" for k in CALIBRATION_GRID)
            line = f"{head}:  T2 {r['T2']:8s} (min d_stab {r['T2_min_d_stab']:+.3f} m, end {r['T2_end']:.2f} s)"
            if r["T2"] == "unstable":
                peaks = "  ".join(f"{k} {v:.1f}" for k, v in r.items() if k.startswith(("T1_", "T3_", "T4_")))
                line += (f"  T1 {r['T1']}  T3 {r['T3']}  T4 {r['T4']}  {peaks}  worst miss "
                         f"{100 * r['worst_miss']:.0f} %")
                if r["admissible"]:
                    line += f"  ADMISSIBLE; peaks change by {100 * r['dt_change']:.1f} % at dt/2"
            print(f"{line}  [{time.process_time() - cpu:.0f} s CPU]", flush=True)
            cpu = time.process_time()
        n_tip = sum(r["T2"] == "unstable" for r in rows)
        print(f"{len(rows)} sets: test 2 unstable in {n_tip}, admissible {sum(r['admissible'] for r in rows)}")
    elif args.set_down:
        for r in set_down_account():
            print(f"v {r['v']:.2f} m/s, gap {1e3 * r['gap']:.0f} mm: drift {1e3 * r['drift']:6.1f} mm; KE at start "
                  f"{r['ke0']:.2f} J, potential energy lost {r['pe_lost']:.2f} J", flush=True)
            for i, (part, rel) in enumerate(zip(r["parts"], r["releases"])):
                print(f"    pad {i + 1}: downhill while sticking {1e3 * part[0]:7.2f} mm, slipping {1e3 * part[1]:7.2f} "
                      f"mm, airborne {1e3 * part[2]:7.2f} mm; {rel} releases", flush=True)
    elif args.leading_impact:
        print("| candidate | outcome | min d_stab [m] | leading contact [s] | L_e there [N m s] | E_rot/E_b there | "
              "spin 40 ms later [N m s] | max E_rot/E_b after |\n|---|---|---|---|---|---|---|---|")
        for r in leading_impact():
            print(f"| {r['case']} | {r['status']} | {r['min_d_stab']:.3f} | {r['t_lead']:.3f} | {r['l_e']:.0f} | "
                  f"{r['ratio_lead']:.2f} | {r['spin_after']:.0f} | {r['ratio_max']:.2f} |", flush=True)
    elif args.pivot:
        rows = pivot_table(args.n)
        for r in rows:
            p = r["pivot"]
            head = f"{r['run']:18s} {r['status']:8s} min d_stab {r['min_d_stab']:6.3f} m"
            if p is None:
                print(f"{head}  leading pads never touch", flush=True)
                continue
            print(f"{head}  leading contact {p.time:.3f} s, line {p.edge[0]}-{p.edge[1]}: L_e {p.angular_momentum:7.1f} "
                  f"N m s (spin {p.spin:7.1f}), I_e {p.inertia:.0f} kg m2, E_rot {p.rotational_energy:6.1f} J, "
                  f"E_b {p.barrier:6.1f} J, E_rot/E_b {p.ratio:+.3f}", flush=True)
        for slope in PIVOT_SLOPES:
            runs = [r for r in rows if r["run"].startswith(f"lunar {slope:.0f} deg")]
            over = sum(r["pivot"] is not None and r["pivot"].ratio > 1.0 for r in runs)
            tipped = sum(r["status"] == "unstable" for r in runs)
            print(f"lunar {slope:.0f} deg: E_rot/E_b > 1 at the leading contact in {over} of {len(runs)}, "
                  f"unstable {tipped} of {len(runs)}", flush=True)
    else:
        for r in friction_sweep(args.friction, args.n):
            print(f"slope {r['slope_deg']:4.1f} deg  mu {r['mu']:.1f}  n={r['n']}: secondary tension median "
                  f"{1e3 * r['q50']:.1f} mm, 90 % {1e3 * r['q90']:.1f} mm, max {1e3 * r['max']:.1f} mm; "
                  f"beyond the limit {100 * r['p_limit']:.1f} %", flush=True)
    return 0
