"""The compiled engine's driver: one touchdown stepped by the compiled kernel (``kernel.py``).

``simulate_touchdown_compiled(spec, terrain, initial, soil, gravity, settings, record, mu)`` ->
TouchdownResult is the ``touchdown.engine: compiled`` side of ``engines.simulate_touchdown`` (the
public entry, which dispatches between this and ``drake_engine``). Here: the touchdown conditions,
the result and the measure names (``TouchdownConditions``, ``TouchdownResult``, ``MEASURES``); the
run's parameters packed into the kernel's slot arrays and its initial state (``_Run``, which the
Drake engine reuses); the loop over ``kernel._advance``; status, reason and measures
(``run_outcome``, both engines); the recorded time series as a Dataset (``_record_row``,
``_dataset``, both engines).

The run stops at the first step that ends unstable (d_stab < 0), at rest or diverged, or at t_max.
Any exception, non-finite state or runaway speed returns ``failed``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from landsafe.lander.spec import LanderSpec
from landsafe.numerics import norm, product
from landsafe.touchdown.bending_rod import BendingRodParams
from landsafe.touchdown.bendix_soil import SOIL_VIRGIN, SoilContactParams
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.engine_thrust import EngineParams
from landsafe.touchdown.footpad_contact import critical_damping
from landsafe.touchdown.ground_clearance import clearance_radius, footprint_offsets
from landsafe.touchdown.honeycomb import HoneycombParams
from landsafe.touchdown.kernel import STEP_DIVERGED, STEP_OK, STEP_UNSTABLE, _advance, _foot_gaps
from landsafe.touchdown.kinematics import quat_rotation
from landsafe.touchdown.plant import C_PT, LanderModel, build_model
from landsafe.touchdown.slots import (G_ALPHA_ACC, G_COM_PLATFORM, G_C_N, G_C_PS, G_C_T, G_DT, G_GRAVITY,
                                      G_I_PLATFORM, G_K_N, G_K_STOP, G_K_T, G_MU, G_MU_PS, G_M_PLATFORM, G_M_TOTAL,
                                      G_ON_SOIL, G_PAD_RADIUS, G_PAD_SOLE, G_REST_HOLD, G_REST_RATE, G_REST_SPEED,
                                      G_SIZE, G_THETA, G_V_REG, G_V_REG_WALL, LO_PAD, O_ACC, O_COM, O_DGC, O_DSTAB,
                                      OUT_LEG, OUT_PER_LEG, O_TILT, TRACK_SIZE, T_ACC, T_CONTACT, T_DGC, T_DSTAB,
                                      T_REST, T_SC, T_SP, T_ST, T_TILT)
from landsafe.touchdown.soils import GRAVITY, LUNAR_REGOLITH, SOILS, Soil
from landsafe.touchdown.terrain import Terrain

MEASURES: dict[str, tuple[str, str]] = {
    "stability_distance": ("m", "minimum stability distance over leg-pair planes and time (eq. 3.10, 6.12)"),
    "ground_clearance": ("m", "minimum ground clearance of the belly envelope (eq. 3.11, 6.13)"),
    "primary_stroke": ("m", "maximum primary-strut compression stroke over legs and time (eq. 6.14)"),
    "secondary_tension": ("m", "maximum secondary-strut extension magnitude (eq. 6.15, positive)"),
    "secondary_compression": ("m", "maximum secondary-strut shortening magnitude (eq. 6.16)"),
    "peak_acceleration": ("m s-2", "peak platform acceleration magnitude, low-pass filtered, gravity excluded"),
    "final_tilt": ("rad", "angle between the platform thrust axis and the vertical at the end of the run"),
    "time_to_rest": ("s", "time from first contact until the lander is at rest (NaN if never)"),
    "max_tilt": ("rad", "maximum angle between the platform thrust axis and the vertical"),
    "final_drift": ("m", "horizontal displacement of the platform from first contact to the end of the run"),
}
"""Measure name -> (units, long_name); ``TouchdownResult.measures`` has exactly these keys."""


@dataclass(frozen=True)
class TouchdownConditions:
    """Touchdown state at first contact (Table 6-1; SI: m/s, rad, m).

    ``v_vertical`` is the sink speed (> 0 downwards); the horizontal velocity has magnitude
    ``v_horizontal`` along the ground-track ``azimuth`` chi (rad from world +x towards +y; the
    terrain's downhill azimuth is measured the same way). Attitude (SPEC-INDEX body frame x up,
    order: :func:`attitude_matrix`): ``roll`` Phi about the vertical axis (Phi = 0: leg 1 towards
    +x; Phi = -45 deg is the 2-2 mode with legs 1, 2 leading into +x), ``pitch`` Theta and
    ``yaw`` Psi the tilts about the body y (towards leg 1) and z_T axes, in the thesis's sign
    convention (``plant.C_PT``: z_T = -(x cross y); Theta < 0 and Psi < 0 tilt the 2-2 mode into
    +x). ``x_offset``, ``y_offset``: horizontal position of the platform axis relative to the
    terrain origin (feature centre). Optional body rates p, q, r (rad/s, about the same axes).
    """

    v_vertical: float = 0.0
    v_horizontal: float = 0.0
    azimuth: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0
    x_offset: float = 0.0
    y_offset: float = 0.0
    rate_p: float = 0.0
    rate_q: float = 0.0
    rate_r: float = 0.0


@dataclass
class TouchdownResult:
    """Outcome of one touchdown: status, reason, measures (keys of MEASURES) and optional series."""

    status: str
    reason: str
    measures: dict[str, float]
    simulated_time: float = 0.0
    steps: int = 0
    timeseries: object = None  # xarray.Dataset when record=True
    final_state: np.ndarray | None = field(default=None, repr=False)


def attitude_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R_WP of the plant frame for the attitude angles (Phi, Theta, Psi) [rad] in the thesis's
    sign convention (axes ``plant.C_PT``: x up, y to leg 1, z = -(x cross y); SPEC-INDEX).

    Reading: roll Phi about the vertical body axis first, then pitch Theta about the rotated
    body y, then yaw Psi about the body z_T, each right-handed about its axis. In the plant frame
    (x to leg 1, y = the spec's body z = -z_T, z up): R_WP = R_z(Phi) R_x(Theta) R_y(-Psi). This
    order is the one under which the thesis's test 1 reading "Psi ~ Theta ~ -15 deg, the
    effective tilt into the downhill direction is 21.2 deg" (5.2.2, a 2-2 lander rotated by
    Phi = -45 deg tilting about one horizontal axis) holds, and with z_T the signs hold too.
    """
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(-yaw), math.sin(-yaw)
    rz = np.array([[cr, -sr, 0.0], [sr, cr, 0.0], [0.0, 0.0, 1.0]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cp, -sp], [0.0, sp, cp]])
    ry = np.array([[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]])
    return product(product(rz, rx), ry)


def attitude_angles(r_wp: np.ndarray) -> tuple[float, float, float]:
    """Inverse of :func:`attitude_matrix`: (Phi, Theta, Psi) [rad], thesis sign convention."""
    theta = math.asin(max(-1.0, min(1.0, r_wp[2, 1])))
    psi = -math.atan2(-r_wp[2, 0], r_wp[2, 2])
    phi = math.atan2(-r_wp[0, 1], r_wp[1, 1])
    return phi, theta, psi


def _rot_to_quat(r: np.ndarray) -> np.ndarray:
    from pydrake.math import RotationMatrix
    quat = RotationMatrix(r).ToQuaternion()
    return np.array([quat.w(), quat.x(), quat.y(), quat.z()])


def _resolve_soil(soil, gravity_code: str):
    if isinstance(soil, Soil) or soil is None:
        return soil
    if soil not in SOILS:
        raise ValueError(f"soil must be one of {sorted(SOILS)} or a Soil, got {soil!r}")
    by_g = SOILS[soil]
    if by_g is None:
        return None
    return by_g.get(gravity_code, LUNAR_REGOLITH)


def _resolve_gravity(gravity) -> tuple[str, float]:
    if isinstance(gravity, str):
        if gravity not in GRAVITY:
            raise ValueError(f"gravity must be one of {sorted(GRAVITY)} or m s-2, got {gravity!r}")
        return gravity, GRAVITY[gravity]
    g = float(gravity)
    if not g > 0.0:
        raise ValueError(f"gravity must be > 0 m s-2, got {g!r}")
    return ("E" if abs(g - GRAVITY["E"]) < abs(g - GRAVITY["L"]) else "L"), g


class _Run:
    """State and parameters of one run (a plain container for the step loop)."""

    def __init__(self, model: LanderModel, terrain: Terrain, initial: TouchdownConditions, soil, g: float,
                 settings: TouchdownConfig, mu_override: float | None):
        spec = model.spec
        self.model = model
        self.settings = settings
        n = model.n_legs
        hcp = HoneycombParams.from_spec(spec.primary_absorber)
        self.hc_a = np.array([hcp.k, *hcp.f_lim, *hcp.stroke])
        self.br_a = np.array(BendingRodParams.from_spec(spec.secondary_absorber), dtype=float)
        pad = spec.leg.footpad
        self.soil_a = np.array(SoilContactParams.build(soil if soil is not None else LUNAR_REGOLITH, pad.radius, g),
                               dtype=float)
        on_soil = soil is not None
        mu = mu_override if mu_override is not None else (pad.friction_soil if on_soil else pad.friction_rigid)
        g_par = np.zeros(G_SIZE)
        g_par[G_DT] = settings.dt
        g_par[G_GRAVITY] = g
        g_par[G_M_PLATFORM] = model.platform_mass
        g_par[G_COM_PLATFORM:G_COM_PLATFORM + 3] = model.platform_com
        g_par[G_PAD_RADIUS] = pad.radius
        g_par[G_PAD_SOLE] = pad.thickness
        g_par[G_K_N] = settings.contact_stiffness
        g_par[G_C_N] = critical_damping(settings.contact_stiffness, model.lower_mass, settings.contact_damping_ratio)
        g_par[G_K_T] = settings.friction_stiffness
        g_par[G_C_T] = critical_damping(settings.friction_stiffness, model.lower_mass, settings.contact_damping_ratio)
        g_par[G_MU] = mu
        g_par[G_ON_SOIL] = 1.0 if on_soil else 0.0
        g_par[G_MU_PS] = spec.primary_absorber.friction if settings.strut_friction else 0.0
        g_par[G_V_REG] = settings.v_reg
        g_par[G_K_STOP] = 10.0 * spec.primary_absorber.stiffness
        g_par[G_M_TOTAL] = model.total_mass
        g_par[G_ALPHA_ACC] = min(1.0, settings.dt / settings.acceleration_filter)
        g_par[G_V_REG_WALL] = 0.01
        g_par[G_THETA] = settings.theta
        g_par[G_REST_SPEED] = settings.rest_speed
        g_par[G_REST_RATE] = settings.rest_rate
        g_par[G_REST_HOLD] = max(1, int(round(settings.rest_hold / settings.dt)))  # steps
        g_par[G_I_PLATFORM:G_I_PLATFORM + 9] = model.platform_inertia.reshape(-1)
        engine = EngineParams.from_spec(spec.engine, model.total_mass, g)
        self.engine_a = np.array([1.0 if engine.enabled else 0.0, engine.thrust, engine.delay, engine.decay_time])
        g_par[G_C_PS] = critical_damping(spec.primary_absorber.stiffness, model.lower_mass, settings.strut_damping_ratio)
        self.g_par = g_par
        self.tp, self.th, self.tgx, self.tgy, self.traw = terrain.kernel_data(
            pad.radius, clearance_radius(spec.footprint_diameter / 2.0), pad.thickness)
        self.offsets = footprint_offsets()
        self.st_hc = np.zeros(n)
        self.st_br = np.zeros((n, 2, 2))
        self.st_anchor = np.zeros((n, 4))
        self.st_fn = np.zeros(n)
        self.st_soil = np.tile(np.array(SOIL_VIRGIN, dtype=float), (n, 1))
        self.st_wall = np.zeros(n)
        self.out = np.zeros(OUT_LEG + OUT_PER_LEG * n)
        self.track = new_track()
        self.x = self._initial_state(initial)

    def _initial_state(self, c: TouchdownConditions) -> np.ndarray:
        model = self.model
        values = [getattr(c, f) for f in c.__dataclass_fields__]
        if not all(math.isfinite(float(v)) for v in values):
            raise ValueError(f"non-finite touchdown conditions {c!r}")
        x = model.default_state()
        r_wp = attitude_matrix(c.roll, c.pitch, c.yaw)
        x[0:4] = _rot_to_quat(r_wp)
        x[4:7] = [c.x_offset, c.y_offset, 0.0]
        gaps = _foot_gaps(x, model.legs, model.index, self.g_par, self.tp, self.th, self.tgx, self.tgy)
        # a vertical shift changes each gap by dz * n_z; iterate for curved terrain
        for _ in range(4):
            x[6] += self.settings.initial_gap - gaps.min()
            gaps = _foot_gaps(x, model.legs, model.index, self.g_par, self.tp, self.th, self.tgx, self.tgy)
        nq = model.nq
        omega_t = np.array([c.rate_p, c.rate_q, c.rate_r])  # thesis body axes (plant.C_PT)
        x[nq:nq + 3] = product(r_wp, product(C_PT, omega_t))
        x[nq + 3:nq + 6] = [c.v_horizontal * math.cos(c.azimuth), c.v_horizontal * math.sin(c.azimuth),
                            -c.v_vertical]
        if not np.all(np.isfinite(x)):  # bad input (terrain, conditions), not a diverged run
            raise ValueError("initial state is not finite (terrain under the pads?)")
        return x

    def advance(self, n_steps: int = 1) -> tuple[int, int]:
        """Take up to ``n_steps`` steps: (code of the last step, steps taken)."""
        m = self.model
        return _advance(n_steps, self.x, m.legs, m.index, self.g_par, self.hc_a, self.br_a, self.soil_a,
                        self.engine_a, self.tp, self.th, self.tgx, self.tgy, self.traw, m.belly_points, self.offsets,
                        self.st_hc, self.st_br, self.st_anchor, self.st_fn, self.st_soil, self.st_wall, self.out,
                        self.track)


def new_track() -> np.ndarray:
    """The running extremes of a run before its first step (layout ``slots.T_*``, ``_track``)."""
    track = np.zeros(TRACK_SIZE)
    track[[T_CONTACT, T_REST]] = math.nan  # no contact, not at rest yet
    track[[T_DSTAB, T_DGC]] = math.inf     # minima start above any value
    return track


def run_outcome(code: int, track: np.ndarray, t_stop: float, r_wp: np.ndarray,
                drift: float) -> tuple[str, str, dict[str, float]]:
    """(status, reason, measures) of a run that ended with step code ``code`` at time ``t_stop``
    [s], from its ``track``, final attitude R_WP and horizontal drift [m] (both engines)."""
    status, reason = "stable", ""
    if code == STEP_DIVERGED:
        status, reason = "failed", "diverged: non-finite or runaway state"
    elif code == STEP_UNSTABLE:
        status, reason = "unstable", f"stability distance < 0 at t = {t_stop:.3f} s"
    if status == "stable" and math.isnan(track[T_CONTACT]):
        status, reason = "failed", "no ground contact within t_max"
    if status == "stable" and math.isnan(track[T_REST]):
        reason = "t_max reached before rest"
    if status == "failed":
        return status, reason, _nan_measures()
    measures = {
        "stability_distance": track[T_DSTAB], "ground_clearance": track[T_DGC], "primary_stroke": track[T_SP],
        "secondary_tension": track[T_ST], "secondary_compression": track[T_SC], "peak_acceleration": track[T_ACC],
        "final_tilt": math.acos(max(-1.0, min(1.0, r_wp[2, 2]))), "time_to_rest": track[T_REST],
        "max_tilt": track[T_TILT], "final_drift": drift,
    }
    return status, reason, {k: float(measures[k]) for k in MEASURES}


def _nan_measures() -> dict[str, float]:
    return {k: math.nan for k in MEASURES}


def simulate_touchdown_compiled(spec: LanderSpec, terrain: Terrain, initial: TouchdownConditions, soil="R",
                                gravity="L", settings: TouchdownConfig | None = None, record: bool = False,
                                mu: float | None = None) -> TouchdownResult:
    """``engines.simulate_touchdown`` on the compiled kernel (``touchdown.engine: compiled``), whatever
    ``settings.engine`` says: same arguments, same contract (never raises on a numerical failure)."""
    settings = settings or TouchdownConfig()
    g_code, g = _resolve_gravity(gravity)
    soil_model = _resolve_soil(soil, g_code)
    try:
        model = build_model(spec)
        run = _Run(model, terrain, initial, soil_model, g, settings, mu)
        return _integrate(run, record)
    except Exception as exc:  # a campaign must get a flagged sample, never an exception
        return TouchdownResult("failed", f"{type(exc).__name__}: {exc}", _nan_measures())


def _integrate(run: _Run, record: bool) -> TouchdownResult:
    s = run.settings
    n = run.model.n_legs
    nq = run.model.nq
    dt = s.dt
    n_steps = int(math.ceil(s.t_max / dt))
    out, x, track = run.out, run.x, run.track
    start_xy = x[4:6].copy()
    rows = []
    steps = 0
    code = STEP_OK
    while steps < n_steps and code == STEP_OK:
        # unrecorded: one compiled call for the whole run; recorded: stop after steps 1, 1 + n, 1 + 2 n, ...
        chunk = n_steps - steps if not record else (1 if steps == 0 else s.record_every)
        code, taken = run.advance(min(chunk, n_steps - steps))
        steps += taken
        if record and code != STEP_DIVERGED and (steps - 1) % s.record_every == 0:
            rows.append(_record_row((steps - 1) * dt, x, nq, out, n))
    status, reason, measures = run_outcome(code, track, (steps - 1) * dt, quat_rotation(x[0], x[1], x[2], x[3]),
                                           norm(x[4:6] - start_xy))
    result = TouchdownResult(status, reason, measures, steps * dt, steps, final_state=x.copy())
    if record and rows:
        result.timeseries = _dataset(rows, n, run.model.spec.name)
    return result


def _record_row(t, x, nq, out, n):
    r_wp = quat_rotation(x[0], x[1], x[2], x[3])
    phi, theta, psi = attitude_angles(r_wp)
    omega_t = product(C_PT.T, product(r_wp.T, x[nq:nq + 3]))
    legs_out = out[OUT_LEG:].reshape(n, OUT_PER_LEG)
    return (t, phi, theta, psi, omega_t[0], omega_t[1], omega_t[2], out[O_TILT], *x[4:7], *x[nq + 3:nq + 6],
            out[O_DSTAB], out[O_DGC], out[O_ACC], legs_out.copy(), out[O_COM:O_COM + 3].copy())


def _dataset(rows, n, name):
    import xarray as xr

    time = np.array([r[0] for r in rows])
    scal = np.array([r[1:17] for r in rows])
    legs = np.stack([r[17] for r in rows])
    leg = np.arange(1, n + 1)
    strut = np.arange(1, 3)
    names = [("roll", "rad", "roll attitude Phi about the vertical body axis (LN 9300)"),
             ("pitch", "rad", "pitch attitude Theta"), ("yaw", "rad", "yaw attitude Psi"),
             ("rate_p", "rad s-1", "body rate p about body x (vertical)"),
             ("rate_q", "rad s-1", "body rate q about body y"),
             ("rate_r", "rad s-1", "body rate r about body z_T = -(x cross y), the thesis's sign"),
             ("tilt", "rad", "angle of the thrust axis from the vertical"),
             ("x", "m", "platform origin x (world)"), ("y", "m", "platform origin y (world)"),
             ("z", "m", "platform origin z (world)"), ("vx", "m s-1", "platform velocity x"),
             ("vy", "m s-1", "platform velocity y"), ("vz", "m s-1", "platform velocity z"),
             ("stability_distance", "m", "stability distance d_stab(t) (eq. 3.10)"),
             ("ground_clearance", "m", "ground clearance d_gc(t) (eq. 3.11)"),
             ("acceleration", "m s-2", "low-pass filtered platform acceleration magnitude")]
    data = {nm: ("time", scal[:, k], {"units": u, "long_name": ln}) for k, (nm, u, ln) in enumerate(names)}
    data["primary_stroke"] = (("time", "leg"), legs[:, :, 0],
                              {"units": "m", "long_name": "primary-strut compression stroke s_p"})
    data["primary_force"] = (("time", "leg"), legs[:, :, 1],
                             {"units": "N", "long_name": "primary-strut honeycomb force (compression +)"})
    data["secondary_extension"] = (("time", "leg", "strut"), legs[:, :, 2:4],
                                   {"units": "m", "long_name": "secondary-strut length change (+ tension)"})
    data["secondary_force"] = (("time", "leg", "strut"), legs[:, :, 4:6],
                               {"units": "N", "long_name": "secondary-strut force (+ tension)"})
    data["pad_normal_force"] = (("time", "leg"), legs[:, :, 6],
                                {"units": "N", "long_name": "footpad normal force on the terrain"})
    data["obstacle_force"] = (("time", "leg"), legs[:, :, 7],
                              {"units": "N", "long_name": "footpad force on the obstacle face"})
    data["pad_position"] = (("time", "leg", "axis"), legs[:, :, LO_PAD:LO_PAD + 3],
                            {"units": "m", "long_name": "footpad joint position (world)"})
    data["com"] = (("time", "axis"), np.stack([r[18] for r in rows]),
                   {"units": "m", "long_name": "system centre of mass (world)"})
    ds = xr.Dataset({k: xr.Variable(*v) for k, v in data.items()},
                    coords={"time": ("time", time, {"units": "s", "long_name": "time since start"}),
                            "axis": ("axis", np.arange(3), {"units": "1", "long_name": "world axis (0: x, 1: y, 2: z)"}),
                            "leg": ("leg", leg, {"units": "1", "long_name": "leg number"}),
                            "strut": ("strut", strut, {"units": "1", "long_name": "secondary strut (a: +delta, b: -delta)"})})
    ds.attrs["lander"] = name
    return ds
