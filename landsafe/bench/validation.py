"""Sensitivity studies of the touchdown readings: ``python -m landsafe.bench validation ...``.

``--contact``   the LEM-4C drop tests 1-3 over pad-contact damping ratio x stiffness, each with the
                contact mode resolved (dt = 0.5 / sqrt(k / m_lower), at most the default step):
                peak primary stroke, secondary compression, min d_stab and the outcome
                (docs/touchdown.md, convergence section; about 40 s).
``--obstacle``  drop tests 1-3 with the obstacle face moved by an offset along the ramp from where
                the leading pads land (``drop_tests.leading_landing``): when the leading pads
                reach the ground and the face, and the outcome (docs/touchdown.md, validation
                section).
``--pivot [-n N]``  the pivot-energy diagnostic (``landsafe.touchdown.validation.pivot_energy``) per
                run: drop tests 1-4, then N Table 6-1 lunar touchdowns of the LEM-4C per slope
                (15 / 20 / 25 deg): angular momentum about the leading-pad line (and its body-spin
                part), the tipping barrier, E_rot / E_b and the run's outcome.
``--calibrate [kerb|mass]``  joint sweep of the open readings against drop tests 1-4 with the kerb
                where the leading pads land (issue #21): ramp friction, pad-rock contact damping
                ratio, pad mass, kerb height and face offset (``kerb``); bending-rod yield forces
                and the measured mass properties within Table 4-1's tolerances (``mass``). A
                set is admissible when test 1 is stable, test 2 unstable, test 3 stable, test 4
                stable with a rebound, the reported peaks and times (T1 at rest at 0.68 s, T2
                past its boundary at 0.66 s) are within 20 % (T1 tilt 21.2 deg, s_p1 95 mm; T3
                s_p1 140 mm, secondary compression 44-80 mm; T4 tension 10-14 mm, s_p1 84 mm)
                and the peaks move < 3 % when dt halves. Test 2 is run first and the others
                only where it tips (``--full``: always) (docs/touchdown.md, "Joint calibration").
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
``--pad-line``   drop test 2 per candidate of issue #21 item 3, both engines: the COM's distance
                from the leading-pad line, tilt and leading strokes; figure
                docs/figures/drop_test_2_pad_line.png (``landsafe.bench.pad_line``).
``--kerb``       drop tests 1-3, both engines: when the face first touches and first carries each
                leading pad after its landing, the pad's along-ramp speed as it lands and how much
                of its crush is done by then; figure docs/figures/drop_test_1_leading_pads.png
                (``landsafe.bench.kerb``, issue 21 item 1).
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
from landsafe.touchdown.terrain import plane_terrain
from landsafe.touchdown.validation.drop_tests import DROP_TESTS, FACE_LOAD, drop_test_setup, face_delay
from landsafe.touchdown.validation.pivot_energy import pivot_energy
from landsafe.touchdown.validation.tipping_barrier import planar_critical_spin, tipping_barrier, tipping_table

CONTACT_GRID = {0.0: (5e8, 2e9, 1e10), 0.1: (5e8, 2e9, 1e10), 0.2: (2e7, 1e8, 5e8, 2e9, 1e10),
                1.0: (2e7, 1e8, 5e8, 2e9, 1e10)}
"""Damping ratio -> contact stiffnesses [N/m] of the sweep (2.4e10 is eq. 3.2's Hertz value)."""
OFFSETS = (0.0, 0.02, -0.02, 0.05, 0.1)
"""Obstacle-face offsets [m] along the ramp from the leading pads' landing of the sweep (0 is the default)."""


def _drop(spec, number, settings, offset=None, record=False, cfg=None):
    cfg = cfg or ValidationConfig()
    if offset is not None:
        cfg = cfg.model_copy(update={"obstacle_offset": offset})
    terrain, cond, mu = drop_test_setup(spec, DROP_TESTS[number], cfg, settings)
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
    for offset in OFFSETS:
        for number in (1, 2, 3):
            res = _drop(spec, number, settings, offset=offset, record=True)
            ds = res.timeseries
            lead = [1, 2] if number != 3 else [1]
            ground = ds.pad_normal_force.sel(leg=lead).max("leg").values > 0.0
            face = ds.obstacle_force.sel(leg=lead).max("leg").values > 0.0
            t = ds.time.values
            rows.append({"offset": offset, "test": number, "status": res.status,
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
    "mu_ramp": (0.2, 0.25, 0.3, 0.4, 0.5),            # 1, pad on the concrete ramp (not stated)
    "contact_damping_ratio": (0.05, 0.2, 1.0),        # pad-rock normal damping (restitution ~0.85 ... 0)
    "pad_mass": (2.7, 4.0),                           # kg (Annex A2: 2.70)
    "obstacle_height": (0.05, 0.1, 0.2),              # m, kerb face height (calibrated reading)
    "offset": (-0.02, 0.0, 0.02),                     # m, face from the leading rims at landing, along the ramp
    "rod_yield": (1.0,),                              # x the Table 3-3 yield forces
    "x_com": (None,),                                 # m, COM above the baseplate; None: the spec's (118 mm)
    "i_xx": (None,),                                  # kg m2, None: the spec's (153.2)
    "clearance": (None,),                             # m, x_gc; None: the spec's (778 mm, Table 5-1)
}
"""``--calibrate`` (``kerb``): the kerb and the contact readings, mass properties at the spec's
(5 x 3 x 2 x 3 x 3 = 270 sets)."""
CALIBRATION_MASS = {
    "mu_ramp": (0.2, 0.25, 0.3), "contact_damping_ratio": (0.2,), "pad_mass": (2.7,), "obstacle_height": (0.05, 0.1),
    "offset": (0.0,),
    "rod_yield": (0.9, 1.0, 1.1),                     # Table 3-3 gives no tolerance: +-10 % (fit of one sample)
    "x_com": (0.107, 0.115, 0.119),                   # Table 4-1: 115 +4 / -8 mm
    "i_xx": (141.4, 158.7),                           # Table 4-1: 141.4 +17.3 / -0 kg m2
    "clearance": (0.778, 0.806),                      # Table 5-1 778 mm; Table 4-1 measured 806 mm
}
"""``--calibrate mass``: rod yield and the measured mass properties within their tolerances around
the kerb sweep's nearest sets (3 x 2 x 3 x 3 x 2 x 2 = 216 sets)."""
CALIBRATION_REFINED = {
    "mu_ramp": (0.3, 0.35, 0.4), "contact_damping_ratio": (0.2, 1.0), "pad_mass": (2.7,), "obstacle_height": (0.05, 0.1),
    "offset": (0.0,), "rod_yield": (1.0, 1.1), "x_com": (0.115, 0.119), "i_xx": (141.4,), "clearance": (0.806,),
}
"""``--calibrate refined``: the mass sweep's tipping direction (the measured 806 mm clearance, I_xx
141.4 kg m2) at ramp friction 0.3-0.4, where test 1 can come to rest (3 x 2 x 2 x 2 x 2 = 48 sets)."""
_NEAR = {"contact_damping_ratio": 0.2, "pad_mass": 2.7, "offset": 0.0, "i_xx": 141.4, "clearance": 0.806}
CALIBRATION_NEAR = (
    {**_NEAR, "mu_ramp": 0.25, "obstacle_height": 0.05, "rod_yield": 1.1, "x_com": 0.119},
    {**_NEAR, "mu_ramp": 0.3, "obstacle_height": 0.1, "rod_yield": 0.9, "x_com": 0.115},
)
"""``--calibrate near``: the mass sweep's set nearest on the peaks (35 %) and its nearest set with
test 1 at rest (1.15 s), to rerun with ``--engine drake``."""
_TIPPING_MASS = {"x_com": 0.119, "i_xx": 141.4, "clearance": 0.806}
CALIBRATION_DRAKE = tuple(
    {"mu_ramp": mu, "contact_damping_ratio": zeta, "pad_mass": 2.7, "obstacle_height": h, "offset": 0.0, **mass}
    for mu in (0.2, 0.25, 0.3, 0.4) for zeta in (0.05, 0.2, 1.0) for h in (0.05, 0.1)
    for mass in ({"rod_yield": 1.0, "x_com": None, "i_xx": None, "clearance": None},
                 {"rod_yield": 1.1, **_TIPPING_MASS}))
"""``--calibrate drake`` (for ``--engine drake``): the kerb sweep's ramp friction, contact damping and
face height, each with the spec's rods and mass properties and with the compiled sweeps' most
favourable corner (rods +10 %, which lowers test 3's secondary compression, and the mass properties
of the tipping direction: x_COM 119 mm, I_xx 141.4 kg m2, clearance 806 mm)
(4 x 3 x 2 x 2 = 48 sets, about 1 h CPU)."""
CALIBRATION_DRAKE_PADS = tuple(
    {"mu_ramp": mu, "contact_damping_ratio": 0.2, "pad_mass": m, "obstacle_height": 0.05, "offset": offset,
     "rod_yield": 1.1, **_TIPPING_MASS, "i_xx": i_xx}
    for mu in (0.2, 0.25) for m, i_xx in ((2.7, 141.4), (4.0, None)) for offset in (-0.02, 0.02))
"""``--calibrate drake-pads`` (for ``--engine drake``): what ``drake`` holds fixed, pad mass 2.7 / 4.0 kg
and the face 2 cm either side of the landing point, at the ramp frictions where test 2 tips on the
Drake engine, with the favourable corner (2 x 2 x 2 = 8 sets). With 4 kg pads I_xx cannot come
down to 141.4 kg m2 (``_variant`` says by how much), so those sets keep the trim masses where they
are (I_xx 160.6 kg m2)."""
CALIBRATIONS = {"kerb": CALIBRATION_GRID, "mass": CALIBRATION_MASS, "refined": CALIBRATION_REFINED,
                "near": CALIBRATION_NEAR, "drake": CALIBRATION_DRAKE, "drake-pads": CALIBRATION_DRAKE_PADS}
TARGETS = {(1, "max_tilt"): (21.2, 21.2), (1, "s_p1"): (95.0, 95.0), (3, "s_p1"): (140.0, 140.0),
           (3, "s_s11_compression"): (44.0, 80.0), (3, "s_s12_compression"): (44.0, 80.0),
           (4, "s_s11_tension"): (10.0, 14.0), (4, "s_s12_tension"): (10.0, 14.0), (4, "s_p1"): (84.0, 84.0)}
"""(test, quantity) -> reported range (thesis 5.2.2-5.2.5, units of ``DROP_TESTS``); admissible within 20 %."""
TIMES = {(1, "time_to_rest"): 0.68, (2, "time_unstable"): 0.66}
"""(test, quantity) -> thesis time [s] (5.2.2: at rest at 0.68 s; 5.2.3: past its boundary at 0.66 s);
admissible within 20 %."""


def _variant(spec, pad_mass: float, rod_yield: float, x_com: float | None = None, i_xx: float | None = None,
             clearance: float | None = None):
    """``spec`` with pad mass [kg], bending-rod forces x ``rod_yield`` (Table 3-3), x_COM [m] (by
    moving the centre tube and the gripper flange on it along x), I_xx [kg m2] (by the trim
    masses' radius) and ground clearance [m] (by the pad joints' height; the pad hangs its
    thickness below its joint); None keeps the spec's value."""
    from landsafe.lander.mass_properties import mass_properties

    data = spec.model_dump()
    data["leg"]["footpad"]["mass"] = pad_mass
    for key in ("tension_a", "tension_c", "compression_a"):
        data["secondary_absorber"][key] *= rod_yield
    if clearance is not None:
        data["leg"]["footpad_joint"]["height"] = -(clearance - data["leg"]["footpad"]["thickness"])
    parts = {p["name"]: p for p in data["platform"]}
    if i_xx is not None:  # I_xx is linear in r_t^2: two evaluations solve it
        trim = parts["trim_mass"]

        def ixx(r2):
            r = math.sqrt(r2)
            trim["positions"] = [[pos[0], r * round(pos[1] / max(abs(pos[1]), abs(pos[2]))),
                                  r * round(pos[2] / max(abs(pos[1]), abs(pos[2])))] for pos in trim["positions"]]
            return mass_properties(type(spec).model_validate(data)).inertia[0, 0]

        r0 = math.hypot(trim["positions"][0][1], trim["positions"][0][2]) ** 2
        i0, i1 = ixx(r0), ixx(r0 + 0.01)
        r2 = r0 + 0.01 * (i_xx - i0) / (i1 - i0)
        if not r2 >= 0.0:
            floor = i0 - r0 * (i1 - i0) / 0.01
            raise ValueError(f"I_xx {i_xx:g} kg m2 is out of reach with pad mass {pad_mass:g} kg: the trim masses "
                             f"on the axis still give {floor:.1f} kg m2")
        ixx(r2)
    props = mass_properties(type(spec).model_validate(data))
    if x_com is not None:
        movers = [parts["center_mass"], parts["gripper_flange"]]
        shift = (x_com - props.com[0]) * props.mass / sum(m["mass"] * len(m["positions"]) for m in movers)
        for m in movers:
            m["positions"] = [[pos[0] + shift, pos[1], pos[2]] for pos in m["positions"]]
    return type(spec).model_validate(data)


def _ours_s_p1(result) -> float:
    return 1e3 * float(result.timeseries.primary_stroke.sel(leg=1).max())


def calibration_sets(grid: dict | tuple, part: tuple[int, int] = (1, 1)) -> list[dict]:
    """The parameter sets of a named calibration: a grid's product, or an explicit tuple of sets;
    ``part`` (k, n) keeps every n-th set from the k-th (1-based), so that n processes share a sweep."""
    import itertools

    k, n = part
    if not 1 <= k <= n:
        raise ValueError(f"calibration part {k}/{n}: expected 1 <= k <= n")
    if isinstance(grid, dict):
        sets = [dict(zip(grid, values)) for values in itertools.product(*grid.values())]
    else:
        sets = [dict(p) for p in grid]
    return sets[k - 1::n]


def calibration_sweep(grid: dict | tuple | None = None, engine: str = "compiled") -> list[dict]:
    """The rows of ``calibration_rows`` as a list."""
    return list(calibration_rows(grid, engine))


def calibration_rows(grid: dict | tuple | None = None, engine: str = "compiled", full: bool = False,
                     part: tuple[int, int] = (1, 1)):
    """Yields the rows of the joint sweep (module docstring) on ``engine`` (``touchdown.engine``): the set, each
    test's outcome, peaks and times, the leading pads' delay from ramp to face, the largest
    relative miss of the reported peaks and times and whether the set is admissible. Tests 1,
    3, 4 run where test 2 tips (all sets with ``full``); the dt/2 check (the engine's own step,
    ``dt`` or ``drake_time_step``) runs on admissible sets; ``part`` as in ``calibration_sets``."""
    from landsafe.touchdown.validation.drop_tests import _ours, drop_test_rows

    base = load_lander_spec(LEM4C)
    step_key = "drake_time_step" if engine == "drake" else "dt"
    for p in calibration_sets(grid or CALIBRATION_GRID, part):
        spec = _variant(base, p["pad_mass"], p["rod_yield"], p["x_com"], p["i_xx"], p["clearance"])
        settings = TouchdownConfig(t_max=1.5, record_every=1, contact_damping_ratio=p["contact_damping_ratio"],
                                   engine=engine)
        cfg = ValidationConfig(mu_ramp=p["mu_ramp"], obstacle_height=p["obstacle_height"],
                               obstacle_offset=p["offset"])
        res2 = _drop(spec, 2, settings, record=True, cfg=cfg)
        row = {**p, "T2": res2.status, "T2_min_d_stab": res2.measures["stability_distance"],
               "T2_end": res2.simulated_time, "face_delay": face_delay(res2, DROP_TESTS[2].leading),
               "face_load_delay": face_delay(res2, DROP_TESTS[2].leading, FACE_LOAD)}
        ours = {(2, "time_unstable"): _ours(res2, "time_unstable")}
        if res2.status == "unstable" or full:
            for number in (1, 3, 4):
                res = _drop(spec, number, settings, record=True, cfg=cfg)
                row[f"T{number}"] = res.status
                if number != 4:
                    lead = DROP_TESTS[number].leading
                    row["face_delay"] = max(row["face_delay"], face_delay(res, lead))
                    row["face_load_delay"] = max(row["face_load_delay"], face_delay(res, lead, FACE_LOAD))
                for r in drop_test_rows(number, res)[1:]:
                    ours[(number, r["quantity"])] = r["ours"]
            miss = 0.0
            for key, (lo, hi) in {**TARGETS, **{k: (v, v) for k, v in TIMES.items()}}.items():
                value = ours.get(key, math.nan)
                row[f"T{key[0]}_{key[1]}"] = value
                miss = max(miss, (lo - value) / lo if value < lo else (value - hi) / hi if value > hi else 0.0) \
                    if math.isfinite(value) else math.inf
            row["worst_miss"] = miss
            row["admissible"] = (row["T1"] == "stable" and row["T2"] == "unstable" and row["T3"] == "stable"
                                 and row["T4"] == "stable" and ours.get((4, "rebound")) == 1.0 and miss <= 0.2)
            if row["admissible"]:  # the campaign-step criterion: < 3 % on the peaks when dt halves
                half = settings.model_copy(update={step_key: getattr(settings, step_key) / 2.0})
                change = 0.0
                for number in (1, 2, 3, 4):
                    fine = _drop(spec, number, half, record=True, cfg=cfg)
                    for r in drop_test_rows(number, fine)[1:]:
                        key = (number, r["quantity"])
                        if key in TARGETS or key == (2, "s_p1"):
                            ref = ours[key] if number != 2 else _ours_s_p1(res2)
                            change = max(change, abs(r["ours"] - ref) / abs(ref))
                row["dt_change"] = change
                row["admissible"] = change < 0.03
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
    ("defaults", (), {}, {}, 2.7),
    ("legs laterally 10x stiffer (bending rods k_ss x 10)", (("br_a", 0, 10.0),), {}, {}, 2.7),
    ("legs laterally 10x softer (k_ss / 10)", (("br_a", 0, 0.1),), {}, {}, 2.7),
    ("honeycomb elastic range 5x softer (k_ps / 5)", (("hc_a", 0, 0.2),), {}, {}, 2.7),
    ("pad mass x 2 (5.4 kg lumped in the lower tube)", (), {}, {}, 5.4),
    ("contact nearly elastic (damping ratio 0.05)", (), {"contact_damping_ratio": 0.05}, {}, 2.7),
    ("contact critically damped (ratio 1.0)", (), {"contact_damping_ratio": 1.0}, {}, 2.7),
    ("ramp friction 0.3", (), {}, {"mu_ramp": 0.3}, 2.7),
    ("ramp friction 1.0", (), {}, {"mu_ramp": 1.0}, 2.7),
    ("no strut friction (eq. 3.8 off)", (), {"strut_friction": False}, {}, 2.7),
    ("face 2 cm downhill of the landing point", (), {}, {"obstacle_offset": 0.02}, 2.7),
    ("face 0.1 m tall", (), {}, {"obstacle_height": 0.1}, 2.7),
)
"""(label, scaled kernel parameters (array, index, factor), TouchdownConfig keys, ValidationConfig keys,
pad mass [kg]) of ``--leading-impact``."""


def leading_impact(number: int = 2) -> list[dict]:
    """Per case of ``LEADING_IMPACT_CASES``: outcome, min d_stab, leading-contact time, L_e and
    E_rot / E_b at it, the body spin 40 ms later and the largest E_rot / E_b after it."""
    from landsafe.touchdown.kernel import STEP_AT_REST, STEP_OK, STEP_UNSTABLE
    from landsafe.touchdown.simulate import _Run
    from landsafe.touchdown.slots import LO_F_N, LO_PAD, OUT_LEG, OUT_PER_LEG, T_DSTAB
    from landsafe.touchdown.validation.pivot_energy import line_energy

    base = load_lander_spec(LEM4C)
    rows = []
    for label, scaled, settings_keys, cfg_keys, pad_mass in LEADING_IMPACT_CASES:
        spec = _variant(base, pad_mass, 1.0)
        cfg = ValidationConfig(**cfg_keys)
        terrain, cond, mu = drop_test_setup(spec, DROP_TESTS[number], cfg)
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


def calibration_line(r: dict) -> str:
    """One printed line of the calibration sweep: the set, test 2, and the rest where run."""
    head = "  ".join(f"{k} {r[k]:g}" if r[k] is not None else f"{k} spec" for k in CALIBRATION_GRID)
    line = (f"{head}:  T2 {r['T2']:8s} (min d_stab {r['T2_min_d_stab']:+.3f} m, end {r['T2_end']:.2f} s)  "
            f"face delay {1e3 * r['face_delay']:.0f} ms (> {FACE_LOAD / 1e3:g} kN: {1e3 * r['face_load_delay']:.0f} ms)")
    if "T1" in r:
        peaks = "  ".join(f"{k} {v:.2f}" for k, v in r.items() if k.startswith(("T1_", "T2_t", "T3_", "T4_")))
        line += f"  T1 {r['T1']}  T3 {r['T3']}  T4 {r['T4']}  {peaks}  worst miss {100 * r['worst_miss']:.0f} %"
        if "dt_change" in r:
            line += f"  peaks change by {100 * r['dt_change']:.1f} % at dt/2"
        if r["admissible"]:
            line += "  ADMISSIBLE"
    return line


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m landsafe.bench validation", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--contact", action="store_true", help="pad-contact damping x stiffness sweep")
    group.add_argument("--obstacle", action="store_true", help="obstacle-face position sweep")
    group.add_argument("--calibrate", nargs="?", const="kerb", choices=tuple(CALIBRATIONS),
                       help="joint sweep of the readings vs drop tests 1-4 (kerb: CALIBRATION_GRID, 270 sets; "
                            "mass: CALIBRATION_MASS, 216 sets; refined: CALIBRATION_REFINED, 48 sets; near: "
                            "CALIBRATION_NEAR, 2 sets for --engine drake; drake: CALIBRATION_DRAKE, 48 sets, and "
                            "drake-pads: CALIBRATION_DRAKE_PADS, 8 sets, for --engine drake)")
    group.add_argument("--set-down", action="store_true", help="set-down ladder with its per-step account")
    group.add_argument("--leading-impact", action="store_true", help="drop test 2's leading impact per candidate")
    group.add_argument("--pivot", action="store_true", help="pivot-energy diagnostic per run")
    group.add_argument("--tipping", action="store_true", help="tipping-barrier benchmark: critical spin per compliance step")
    group.add_argument("--pad-line", action="store_true",
                       help="drop test 2: COM to leading-pad line per candidate, both engines (landsafe.bench.pad_line)")
    group.add_argument("--kerb", action="store_true",
                       help="drop tests 1-3: the kerb's catch of the leading pads, both engines (landsafe.bench.kerb)")
    group.add_argument("--friction", metavar="SPEC", help="secondary tension vs pad friction for a lander spec")
    parser.add_argument("-n", type=int, default=60, help="with --friction: touchdowns per case (default 60); with --pivot: lunar "
                                                         "touchdowns per slope (default 60)")
    parser.add_argument("--engine", choices=("compiled", "drake"), default="compiled",
                        help="with --calibrate: touchdown engine of the drop tests (drake: 10-20 s CPU per test)")
    parser.add_argument("--drake-steps", choices=("ends", "all", "none"), default="ends",
                        help="with --tipping: compliance steps also run on the Drake engine (default: the locked "
                             "and the stated model)")
    parser.add_argument("--full", action="store_true", help="with --calibrate: run tests 1, 3, 4 on every set")
    parser.add_argument("--part", default="1/1", metavar="K/N",
                        help="with --calibrate: every N-th set from the K-th, to share a sweep among N processes")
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
            print(f"offset {r['offset']:+.2f} m  test {r['test']}: {r['status']:8s} leading pads on ground {r['t_ground']:.2f} s, "
                  f"on face {r['t_face']:.2f} s;  min d_stab {r['stability_distance']:.2f} m  max tilt "
                  f"{math.degrees(r['max_tilt']):.1f} deg  s_p {1e3 * r['primary_stroke']:.0f} mm", flush=True)
    elif args.calibrate is not None:
        rows, cpu = [], time.process_time()
        try:
            part = tuple(int(x) for x in args.part.split("/"))
            if len(part) != 2:
                raise ValueError
            calibration_sets((), part)
        except ValueError:
            parser.error(f"--part {args.part!r}: expected K/N with 1 <= K <= N")
        for r in calibration_rows(CALIBRATIONS[args.calibrate], args.engine, args.full, part):
            rows.append(r)
            print(calibration_line(r) + f"  [{time.process_time() - cpu:.0f} s CPU]", flush=True)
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
    elif args.pad_line:
        from pathlib import Path

        from landsafe.bench.pad_line import pad_line_figure, pad_line_rows

        rows = pad_line_rows(load_lander_spec(LEM4C))
        print("| candidate | engine | outcome | min d_stab [m] | d at leading contact [m] | min d 0.15-0.66 s [m] | "
              "max tilt [deg] | s_p1 [mm] |\n|---|---|---|---|---|---|---|---|")
        for r in rows:
            print(f"| {r['case']} | {r['engine']} | {r['status']} | {r['min_d_stab']:.3f} | {r.get('d_lead', math.nan):.3f} "
                  f"| {r.get('d_min', math.nan):.3f} | {r.get('max_tilt', math.nan):.1f} | "
                  f"{r.get('s_p1_max', math.nan):.0f} |", flush=True)
        figure = Path("docs/figures/drop_test_2_pad_line.png")
        figure.parent.mkdir(parents=True, exist_ok=True)
        pad_line_figure(rows, figure)
        print(f"figure: {figure}")
    elif args.kerb:
        from pathlib import Path

        from landsafe.bench.kerb import approach_figure, approach_tracks, kerb_rows

        spec = load_lander_spec(LEM4C)
        print("| test | leg | engine | ramp [s] | face touch [s] | face > 1 kN [s] | delay [ms] | max face force in 20 ms [kN] "
              "| speed along the ramp at landing [m/s] | crush done at the load |\n|---|---|---|---|---|---|---|---|---|---|")
        for r in kerb_rows(spec):
            print(f"| {r['test']} | {r['leg']} | {r['engine']} | {r['t_ground']:.4f} | {r['t_touch']:.4f} | {r['t_load']:.4f} | "
                  f"{1e3 * (r['t_load'] - r['t_ground']):.1f} | {1e-3 * r['max_face_force']:.2f} | {r['speed']:+.2f} | "
                  f"{100 * r['crushed']:.0f} % |", flush=True)
        figure = Path("docs/figures/drop_test_1_leading_pads.png")
        figure.parent.mkdir(parents=True, exist_ok=True)
        approach_figure(approach_tracks(spec), ValidationConfig().obstacle_height, figure)
        print(f"figure: {figure}")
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
