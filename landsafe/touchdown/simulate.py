"""One touchdown: the Drake plant of ``plant.py`` stepped by a linearly implicit integrator.

``simulate_touchdown(spec, terrain, initial, soil, gravity, settings, record)`` -> TouchdownResult.

Integrator (docs/touchdown.md). The whole time loop runs compiled (``_advance``). Each step of
length dt takes the mass matrix M(q) and the bias C(q, v) v of the plant from ``mass_matrix``
and the generalised gravity forces from the bodies' COM rows (both equal to Drake's
``CalcMassMatrix``, ``CalcBiasTerm`` and ``CalcGravityGeneralizedForces`` of the same plant, see
tests/touchdown/test_mass_matrix.py and test_plant.py; Drake through its Python bindings cost
two fifths of every step), evaluates every force law of chapter 3 (the pure laws ``honeycomb``,
``bending_rod``, ``footpad_contact``, ``bendix_soil``, ``strut_friction``, ``engine_thrust``,
compiled unchanged with numba) at (q_n, v_n), together with their tangent stiffness K and
damping D in generalised coordinates (J^T k J per element), and solves for the theta-point
velocity w

    (M / theta + dt D + theta dt^2 K) w = M v_n / theta + dt (D v_n + tau_n),
    q_n+1 = q_n + dt w,   v_n+1 = (w - (1 - theta) v_n) / theta

(theta = 0.6 by default, see ``TouchdownConfig.theta``; 1: linearly implicit Euler; 0.5: trapezoidal,
energy-conserving).
Stiff springs (contact penalty, k_ps, k_ss, stick friction) are integrated implicitly; dt is
chosen by the convergence study. Unilateral contacts (pad on ground, pad rim against the
obstacle face) are resolved by a monotone active-set iteration on the same linear system
(``unilateral_contact``), so there is no explicit penetration impulse at contact onset and
identical pads take identical branches.

Why the planning prototype slid and hopped downhill on a 15 deg slope, and the fix: its
friction did not act in the step of an impact (lagged or regularised friction), so every pad
impact or chatter bounce -- whose normal impulse on a tilted plane points partly downhill --
pushed the lander downhill; the pads chattered (undamped penalty contact on the lower strut and
pad against the honeycomb spring) and rolled (contact sphere on a free pad joint). Here the
contact force acts at the pad joint (no rolling), the contact is implicit and damped, and the
pad friction is the elastic-plastic stick-slip law (true stiction, no creep) evaluated with
this step's normal force: a first unilateral solve gives the normal forces, the friction (its
sticking spring implicit) is added, the system is solved again.
``tests/touchdown/test_verification.py::test_gentle_set_down_on_15_deg_slope`` proves it: set
down on a 15 deg slope with mu = 0.5 the lander drifts < 1 mm in 3 s; with mu = 0.2 it slides.

Measures (3.4, 6.12-6.16) are taken every step; the run stops when d_stab < 0 (unstable), at
rest, or at t_max. Any exception, non-finite state or runaway speed returns ``failed``.
"""

from __future__ import annotations

import math
import types
from dataclasses import dataclass, field
from typing import NamedTuple

import numba
import numpy as np

from landsafe.lander.spec import LanderSpec
from landsafe.numerics import norm, product
from landsafe.touchdown.bending_rod import BendingRodParams, BendingRodState, bending_rod_force
from landsafe.touchdown.bendix_soil import SOIL_VIRGIN, SoilContactParams, SoilState, bendix_soil_force
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.engine_thrust import EngineParams, engine_thrust
from landsafe.touchdown.footpad_contact import critical_damping, stick_slip_friction
from landsafe.touchdown.ground_clearance import clearance_radius, footprint_offsets, ground_clearance_kernel
from landsafe.touchdown.honeycomb import HoneycombParams, honeycomb_force
from landsafe.touchdown.kinematics import (dot, jacobian_row_into, leg_frames_into, leg_kinematics, new_frames,
                                           place_into, quat_rotation, tangent_basis_into)
from landsafe.touchdown.mass_matrix import mass_matrix_and_bias_into, new_mass_scratch
from landsafe.touchdown.plant import (C_PT, I_QS, I_VS, L_CL, L_CU, L_JLOW, L_JUNC, L_LEN, L_ML, L_MU, L_SECA, L_SECB,
                                      L_SECL, LanderModel, build_model)
from landsafe.touchdown.slots import (CT_C, CT_F, CT_F0, CT_GAP, CT_K, CT_KIND, CT_ON, CT_SIZE, CT_USED, FR_SIZE,
                                      FR_T1, FR_T2, FR_U, G_ALPHA_ACC, G_COM_PLATFORM, G_C_N, G_C_PS, G_C_T, G_DT,
                                      G_GRAVITY, G_I_PLATFORM, G_K_N, G_K_STOP, G_K_T, G_MU, G_MU_PS, G_M_PLATFORM,
                                      G_M_TOTAL, G_ON_SOIL, G_PAD_RADIUS, G_PAD_SOLE, G_REST_HOLD, G_REST_RATE,
                                      G_REST_SPEED, G_SIZE, G_THETA, G_THRUST, G_V_REG, G_V_REG_WALL, LO_CONTACT,
                                      LO_EXT, LO_F_N, LO_F_PS, LO_F_SEC, LO_F_WALL, LO_PAD, LO_STROKE, OUT_LEG,
                                      OUT_PER_LEG, O_ACC, O_ACC_VEC, O_COM, O_DGC, O_DSTAB, O_EXT_MAX, O_N_ACTIVE,
                                      O_N_SOLVES, O_PAD_SPEED, O_RATE, O_SHORT_MAX, O_SPEED, O_STROKE_MAX, O_TILT,
                                      TP_HAS_WALL, TP_RAMP_NORMAL, TP_WALL_HEIGHT, TP_WALL_NORMAL, TP_WALL_POINT,
                                      TRACK_SIZE, T_ACC, T_CONTACT, T_DGC, T_DSTAB, T_REST, T_REST_COUNT, T_SC, T_SP,
                                      T_ST, T_STEP, T_TILT, W3_ATT, W3_COM, W3_COM_L, W3_COM_P, W3_COM_U, W3_E,
                                      W3_F_SEC, W3_KNEE, W3_NRM, W3_SIZE, W3_T1, W3_T2, W3_Z_UP, WM_A, WM_ACTIVE, WM_D,
                                      WM_K, WM_SIZE, WV_RHS_BASE, WV_ROW_A, WV_ROW_B, WV_SIZE, WV_TAU, WV_V_NEW, WV_W)
from landsafe.touchdown.soils import GRAVITY, LUNAR_REGOLITH, SOILS, Soil
from landsafe.touchdown.stability_distance import stability_distance_kernel
from landsafe.touchdown.strut_friction import normal_force_on_axis, strut_friction_force
from landsafe.touchdown.terrain import Terrain, pad_terrain
from landsafe.touchdown.unilateral_contact import add_outer, solve_unilateral_into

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

_FD = 1.0e-7          # m (or m/s): step of the finite-difference tangents of the force laws
_MAX_SPEED = 100.0    # m/s: any generalised speed above this is a diverged run
_STOP_TOL = 1.0e-7    # m: the end stop engages beyond round-off of the deployed stroke (s = 0), so
                      # that identical legs take identical branches (symmetric drops stay symmetric)
STEP_OK, STEP_DIVERGED, STEP_UNSTABLE, STEP_AT_REST = range(4)

def _jit_with_helpers(func, helpers: tuple[str, ...]):
    """numba-compile one of the pure force laws together with the module-level helpers it calls.

    The laws are plain Python (readable, unit-tested on their own); numba compiles them unchanged. A law
    that calls helpers of its module gets a copy of its globals in which those helpers are the
    compiled versions (the helpers' own globals are shared the same way)."""
    glb = dict(func.__globals__)
    for name in helpers:
        helper = glb[name]
        glb[name] = numba.njit(cache=True)(types.FunctionType(helper.__code__, glb, name, helper.__defaults__))
    compiled = numba.njit(cache=True)(types.FunctionType(func.__code__, glb, func.__name__, func.__defaults__))
    glb[func.__name__] = compiled  # a law may call itself (bendix_soil's branch switch)
    return compiled


_hc = numba.njit(cache=True)(honeycomb_force)
_br = numba.njit(cache=True)(bending_rod_force)
_soil = _jit_with_helpers(bendix_soil_force, ("relative_density", "strength_coefficient", "drag_coefficient",
                                               "strength_rate", "drag_factor", "bearing_capacity", "drag_force"))
_stick = numba.njit(cache=True)(stick_slip_friction)
_strut_fric = numba.njit(cache=True)(strut_friction_force)
_normal_on_axis = numba.njit(cache=True)(normal_force_on_axis)
_thrust = numba.njit(cache=True)(engine_thrust)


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


# ---------------------------------------------------------------------------------------------
# numba kernel
# ---------------------------------------------------------------------------------------------
class Workspace(NamedTuple):
    """Scratch of one run's steps, allocated once per ``_advance`` (``new_workspace``) so that the
    parts of ``_step`` allocate nothing: numba puts every temporary array on the heap (about
    50-100 ns each), and the step used to make over a hundred. Layouts in ``slots``."""

    mats: np.ndarray      # (WM_SIZE, nv, nv): K, D, the step matrix, its active-set copy (WM_*)
    vecs: np.ndarray      # (WV_SIZE, nv): tau, right-hand sides, w, v_n+1, scratch rows (WV_*)
    v3: np.ndarray        # (W3_SIZE, 3): the 3-vectors of the force assembly (W3_*)
    contacts: np.ndarray  # (CT_SIZE, 2 n): the unilateral contacts (CT_*), pad i: 2 i ground, 2 i + 1 face
    c_rows: np.ndarray    # (2 n, nv): their Jacobian rows
    fr_rows: np.ndarray   # (2 n, nv): Jacobian rows of pad i's friction tangents t1, t2 (2 i, 2 i + 1)
    fr: np.ndarray        # (n, FR_SIZE): pad i's tangents and stick-spring elongation (FR_*)
    pads: np.ndarray      # (n, 3): m, pad joints, world
    belly_w: np.ndarray   # (m, 3): m, belly points, world


@numba.njit(cache=True)
def new_workspace(n, nv, n_belly):
    """The ``Workspace`` of a lander with n legs, nv generalised speeds and n_belly belly points."""
    v3 = np.zeros((W3_SIZE, 3))
    v3[W3_Z_UP, 2] = 1.0
    return Workspace(np.zeros((WM_SIZE, nv, nv)), np.zeros((WV_SIZE, nv)), v3, np.zeros((CT_SIZE, 2 * n)),
                     np.zeros((2 * n, nv)), np.zeros((2 * n, nv)), np.zeros((n, FR_SIZE)), np.zeros((n, 3)),
                     np.zeros((n_belly, 3)))


@numba.njit(cache=True)
def _step(x, m_mat, cv, frames, legs, index, g_par, hc_a, br_a, soil_a, tp, th, tgx, tgy, traw,
          belly, offsets, st_hc, st_br, st_anchor, st_fn, st_soil, st_wall, out, track, ws):
    """Advance x = [q; v] by one step in place, given M(q), C(q, v) v and the leg frames
    (``leg_frames_into``) at its start; update force-law states, ``out`` and the run's extremes in
    ``track`` (``_track``). Returns STEP_OK, STEP_DIVERGED (non-finite or runaway
    state), STEP_UNSTABLE (d_stab < 0 after first contact) or STEP_AT_REST.

    The step in five parts, each writing into the run's ``Workspace`` ``ws``: the force assembly
    at (q_n, v_n) (``_assemble_forces``), the measures of the step's start (``_start_measures``,
    eq. 3.10, 3.11), the implicit solve with its unilateral contacts and pad friction
    (``_contact_solve``), the measures of the solve (``_solve_measures``) and the attitude and
    position update (``_update_positions``).

    The force-law parameters arrive packed in float arrays (``_Run``) and are rebuilt
    into their NamedTuples here: numba unboxes a NamedTuple argument field by field on every
    call (about 4 us of a 30 us step), an array in a fraction of that."""
    n_stages = (hc_a.shape[0] - 1) // 2
    hcp = HoneycombParams(hc_a[0], hc_a[1:1 + n_stages], hc_a[1 + n_stages:1 + 2 * n_stages])
    brp = BendingRodParams(br_a[0], br_a[1], br_a[2], br_a[3], br_a[4], br_a[5])
    soilp = SoilContactParams(soil_a[0], soil_a[1], soil_a[2], soil_a[3], soil_a[4], soil_a[5], soil_a[6],
                              soil_a[7], soil_a[8], soil_a[9], soil_a[10], soil_a[11], soil_a[12])
    nv = m_mat.shape[0]
    nq = x.shape[0] - nv
    q = x[:nq]
    v = x[nq:]
    max_pad_speed = _assemble_forces(q, v, cv, frames, legs, index, g_par, hcp, brp, soilp, tp, th, tgx, tgy,
                                     st_hc, st_br, st_anchor, st_soil, st_wall, out, ws)
    _start_measures(out, q, frames[0], belly, tp, traw, offsets, g_par, max_pad_speed, ws)
    n_solves = _contact_solve(m_mat, v, g_par, st_anchor, ws)
    theta = g_par[G_THETA]
    w_pos = ws.vecs[WV_W]  # theta-point velocity: q+ = q + dt w, v+ = (w - (1 - theta) v) / theta
    v_new = ws.vecs[WV_V_NEW]
    for a in range(nv):
        v_new[a] = (w_pos[a] - (1.0 - theta) * v[a]) / theta
    _solve_measures(out, n_solves, frames[0], st_fn, st_wall, ws.contacts[CT_F])
    for a in range(nv):
        if not math.isfinite(v_new[a]) or abs(v_new[a]) > _MAX_SPEED:
            return STEP_DIVERGED
    _filter_acceleration(out, v_new, v, g_par)
    _update_positions(q, w_pos, index, g_par[G_DT])
    for a in range(nv):
        v[a] = v_new[a]
    for a in range(nq):
        if not math.isfinite(q[a]):
            return STEP_DIVERGED
    out[O_SPEED] = math.sqrt(v[3] ** 2 + v[4] ** 2 + v[5] ** 2)  # platform speed after the step
    out[O_RATE] = math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2)  # platform rate after the step
    return _track(track, out, g_par)


@numba.njit(cache=True, inline="always")
def _assemble_forces(q, v, cv, frames, legs, index, g_par, hcp, brp, soilp, tp, th, tgx, tgy, st_hc, st_br,
                     st_anchor, st_soil, st_wall, out, ws):
    """Generalised forces tau_n (``ws.vecs[WV_TAU]``), tangent stiffness K and damping D
    (``ws.mats[WM_K]``, ``[WM_D]``; J^T k J per element) of every force law of chapter 3 at
    (q_n, v_n), and the unilateral contacts (``ws.contacts``, ``ws.c_rows``) and pad-friction rows
    (``ws.fr_rows``, ``ws.fr``) the solve needs (``_contact_solve``).

    tau_n = -C(q, v) v + sum_b m_b J_b^T g (the generalised gravity forces, equal to Drake's
    ``CalcGravityGeneralizedForces``, tests/touchdown/test_plant.py, assembled with the bodies' COM
    rows) + the main engine (eq. 3.9) + per leg the honeycomb (Table 3-2) with its structural
    damping and end stop, the bending rods (Table 3-3), the strut friction (eq. 3.8), the soil
    (``bendix_soil``) or rigid pad contact and the obstacle face. Updates the laws' states
    (``st_*``), the per-leg slots of ``out``, ``ws.pads`` and the mass-weighted COM sum
    ``ws.v3[W3_COM]``; returns the fastest pad speed [m s-1]."""
    n = legs.shape[0]
    nv = cv.shape[0]
    grav = g_par[G_GRAVITY]
    r_wp, hips, r_wus, a0s, a1s, ezs = frames
    p_p = q[4:7]
    z_up = ws.v3[W3_Z_UP]
    com_p = ws.v3[W3_COM_P]
    com = ws.v3[W3_COM]
    tau = ws.vecs[WV_TAU]
    row_a = ws.vecs[WV_ROW_A]
    place_into(com_p, p_p, r_wp, g_par, G_COM_PLATFORM)
    for kk in range(3):
        com[kk] = g_par[G_M_PLATFORM] * com_p[kk]
    # a platform row reads no leg axes: the hip and axis arguments are placeholders
    jacobian_row_into(row_a, com_p, z_up, 0, p_p, p_p, z_up, z_up, z_up, index[0, 3:6])
    w_plat = grav * g_par[G_M_PLATFORM]
    for a in range(nv):
        tau[a] = -cv[a] - w_plat * row_a[a]
    thrust = g_par[G_THRUST]
    if thrust != 0.0:  # main engine (eq. 3.9) along the thrust axis through the platform origin
        for kk in range(3):
            tau[3 + kk] += thrust * r_wp[kk, 2]
    ws.mats[WM_K] = 0.0
    ws.mats[WM_D] = 0.0
    ws.contacts[:] = 0.0
    max_pad_speed = 0.0
    for i in range(n):
        iv = index[i, 3:6]
        hip, a0, a1, ez = hips[i], a0s[i], a1s[i], ezs[i]
        s = q[index[i, I_QS]]
        sdot = v[index[i, I_VS]]
        base = OUT_LEG + OUT_PER_LEG * i
        _leg_gravity(i, s, legs, grav, p_p, hip, r_wus[i], a0, a1, ez, iv, ws)
        _primary_strut(i, s, sdot, iv[2], hcp, st_hc, g_par, ws, out, base)
        _secondary_struts(i, s, legs, r_wp, p_p, hip, a0, a1, ez, iv, brp, st_br, ws, out, base)
        if g_par[G_MU_PS] > 0.0:
            _strut_friction(sdot, ez, iv[2], g_par, ws)
        foot = ws.pads[i]
        for kk in range(3):
            foot[kk] = hip[kk] - (legs[i, L_LEN] - s) * ez[kk]
        _pad_on_ground(i, foot, v, p_p, hip, a0, a1, ez, iv, g_par, soilp, tp, th, tgx, tgy, st_soil, st_anchor, ws)
        if tp[TP_HAS_WALL] != 0.0:
            _pad_on_face(i, foot, v, p_p, hip, a0, a1, ez, iv, g_par, tp, st_wall[i], ws)
        max_pad_speed = max(max_pad_speed, _pad_speed(v, foot, p_p, hip, a0, a1, ez, iv))
        out[base + LO_PAD] = foot[0]
        out[base + LO_PAD + 1] = foot[1]
        out[base + LO_PAD + 2] = foot[2]
    return max_pad_speed


@numba.njit(cache=True, inline="always")
def _leg_gravity(i, s, legs, grav, p_p, hip, r_wu, a0, a1, ez, iv, ws):
    """Gravity on the upper and lower tube of leg i through their COM rows; adds their mass-weighted
    COMs to ``ws.v3[W3_COM]``."""
    com_u = ws.v3[W3_COM_U]
    place_into(com_u, hip, r_wu, legs[i], L_CU)
    com_l = ws.v3[W3_COM_L]
    for kk in range(3):
        com_l[kk] = hip[kk] + s * ez[kk]
    place_into(com_l, com_l, r_wu, legs[i], L_CL)
    com = ws.v3[W3_COM]
    for kk in range(3):
        com[kk] += legs[i, L_MU] * com_u[kk] + legs[i, L_ML] * com_l[kk]
    z_up = ws.v3[W3_Z_UP]
    row_a = ws.vecs[WV_ROW_A]
    row_b = ws.vecs[WV_ROW_B]
    jacobian_row_into(row_a, com_u, z_up, 1, p_p, hip, a0, a1, ez, iv)
    jacobian_row_into(row_b, com_l, z_up, 2, p_p, hip, a0, a1, ez, iv)
    tau = ws.vecs[WV_TAU]
    for a in range(ws.vecs.shape[1]):
        tau[a] -= grav * legs[i, L_MU] * row_a[a]
        tau[a] -= grav * legs[i, L_ML] * row_b[a]


@numba.njit(cache=True, inline="always")
def _primary_strut(i, s, sdot, k, hcp, st_hc, g_par, ws, out, base):
    """Staged honeycomb of leg i (Table 3-2, compression only) on its stroke coordinate k, with the
    structural damping of the loaded stack and the mechanical end stop of the deployed strut."""
    tau = ws.vecs[WV_TAU]
    kmat = ws.mats[WM_K]
    dmat = ws.mats[WM_D]
    plastic0 = st_hc[i]
    f_ps, plastic = _hc(s, plastic0, hcp)
    f_ps2, _ = _hc(s + _FD, plastic0, hcp)
    st_hc[i] = plastic
    tau[k] -= f_ps
    kmat[k, k] += max(f_ps2 - f_ps, 0.0) / _FD
    c_ps = g_par[G_C_PS]
    if f_ps > 0.0 and c_ps > 0.0:
        tau[k] -= c_ps * sdot
        dmat[k, k] += c_ps
    if s < -_STOP_TOL:
        k_stop = g_par[G_K_STOP]
        tau[k] -= k_stop * s
        kmat[k, k] += k_stop
    out[base + LO_STROKE] = s
    out[base + LO_F_PS] = f_ps


@numba.njit(cache=True, inline="always")
def _secondary_struts(i, s, legs, r_wp, p_p, hip, a0, a1, ez, iv, brp, st_br, ws, out, base):
    """The two bending-rod secondary struts of leg i (Table 3-3), massless two-force members between
    their platform attachment and the junction on the upper (cantilever) or lower (inverted tripod)
    tube; their force on the primary strut (world, for eq. 3.8) goes to ``ws.v3[W3_F_SEC]``."""
    nv = ws.vecs.shape[1]
    tau = ws.vecs[WV_TAU]
    kmat = ws.mats[WM_K]
    row = ws.vecs[WV_ROW_A]
    row_b = ws.vecs[WV_ROW_B]
    knee = ws.v3[W3_KNEE]
    att = ws.v3[W3_ATT]
    e = ws.v3[W3_E]
    f_sec = ws.v3[W3_F_SEC]
    if legs[i, L_JLOW] != 0.0:
        for kk in range(3):
            knee[kk] = hip[kk] + (s - legs[i, L_JUNC]) * ez[kk]
        knee_body = 2
    else:
        for kk in range(3):
            knee[kk] = hip[kk] - legs[i, L_JUNC] * ez[kk]
        knee_body = 1
    f_sec[:] = 0.0
    for j in range(2):
        place_into(att, p_p, r_wp, legs[i], L_SECA if j == 0 else L_SECB)
        for kk in range(3):
            e[kk] = knee[kk] - att[kk]
        length = math.sqrt(dot(e, e))
        for kk in range(3):
            e[kk] /= length
        ext = length - legs[i, L_SECL + j]
        st0 = BendingRodState(st_br[i, j, 0], st_br[i, j, 1])
        f_b, st1 = _br(ext, st0, brp)
        f_b2, _ = _br(ext + _FD, st0, brp)
        st_br[i, j, 0] = st1[0]
        st_br[i, j, 1] = st1[1]
        jacobian_row_into(row, knee, e, knee_body, p_p, hip, a0, a1, ez, iv)
        jacobian_row_into(row_b, att, e, 0, p_p, hip, a0, a1, ez, iv)
        for a in range(nv):
            row[a] -= row_b[a]
            tau[a] -= f_b * row[a]
        kt = max(f_b2 - f_b, 0.0) / _FD
        for a in range(nv):
            if row[a] != 0.0:
                for b in range(nv):
                    kmat[a, b] += kt * row[a] * row[b]
        for kk in range(3):
            f_sec[kk] -= f_b * e[kk]  # force of this strut on the primary strut
        out[base + LO_EXT + j] = ext
        out[base + LO_F_SEC + j] = f_b


@numba.njit(cache=True, inline="always")
def _strut_friction(sdot, ez, k, g_par, ws):
    """Coulomb friction in the telescoping primary strut (eq. 3.8) under the normal force of the
    secondary struts (``ws.v3[W3_F_SEC]``), on stroke coordinate k; implicit while slow."""
    mu_ps = g_par[G_MU_PS]
    v_reg = g_par[G_V_REG]
    f_sec = ws.v3[W3_F_SEC]
    f_n_axis = _normal_on_axis(f_sec[0], f_sec[1], f_sec[2], ez[0], ez[1], ez[2])
    ws.vecs[WV_TAU, k] += _strut_fric(sdot, f_n_axis, mu_ps, v_reg)
    if abs(sdot) < v_reg:
        ws.mats[WM_D, k, k] += mu_ps * f_n_axis / v_reg


@numba.njit(cache=True, inline="always")
def _pad_on_ground(i, foot, v, p_p, hip, a0, a1, ez, iv, g_par, soilp, tp, th, tgx, tgy, st_soil, st_anchor, ws):
    """Unilateral contact 2 i of pad i with the terrain along its normal (``terrain.pad_terrain``):
    the soil law (``bendix_soil``) with its finite-difference tangents, or the rigid spring-damper;
    and the pad's tangent rows for the friction on the ground, the elastic-plastic stick-slip law
    (eq. 3.3 with true stiction) that ``_contact_solve`` applies between its two unilateral
    solves with this step's normal force (no lag)."""
    contacts = ws.contacts
    fr = ws.fr
    d_sole = g_par[G_PAD_SOLE]
    dt = g_par[G_DT]
    h, hx, hy = pad_terrain(tp, th, tgx, tgy, foot[0], foot[1], foot[2] - d_sole)
    nrm = ws.v3[W3_NRM]
    nrm[0] = -hx
    nrm[1] = -hy
    nrm[2] = 1.0
    norm = math.sqrt(dot(nrm, nrm))
    for kk in range(3):
        nrm[kk] /= norm
    gap = (foot[2] - h) * nrm[2] - d_sole
    ci = 2 * i
    jn = ws.c_rows[ci]
    jacobian_row_into(jn, foot, nrm, 2, p_p, hip, a0, a1, ez, iv)
    gap_rate = dot(jn, v)
    contacts[CT_GAP, ci] = gap
    contacts[CT_USED, ci] = 1.0
    if g_par[G_ON_SOIL] != 0.0:
        st0 = SoilState(st_soil[i, 0], st_soil[i, 1], st_soil[i, 2], int(st_soil[i, 3]))
        depth = -gap
        f_s, st1 = _soil(depth, -gap_rate, st0, soilp)
        f_k, _ = _soil(depth + _FD, -gap_rate, st0, soilp)
        f_c, _ = _soil(depth, -gap_rate + _FD, st0, soilp)
        st_soil[i, 0] = st1[0]
        st_soil[i, 1] = st1[1]
        st_soil[i, 2] = st1[2]
        st_soil[i, 3] = st1[3]
        contacts[CT_KIND, ci] = 1.0
        contacts[CT_F0, ci] = f_s
        contacts[CT_K, ci] = max(f_k - f_s, 0.0) / _FD
        contacts[CT_C, ci] = max(f_c - f_s, 0.0) / _FD
        contacts[CT_ON, ci] = 1.0 if f_s > 0.0 else 0.0
    else:
        contacts[CT_K, ci] = g_par[G_K_N]
        contacts[CT_C, ci] = g_par[G_C_N]
        contacts[CT_ON, ci] = 1.0 if gap + dt * gap_rate < 0.0 else 0.0
    t1 = fr[i, FR_T1:FR_T1 + 3]
    t2 = fr[i, FR_T2:FR_T2 + 3]
    tangent_basis_into(t1, t2, nrm)
    jacobian_row_into(ws.fr_rows[ci], foot, t1, 2, p_p, hip, a0, a1, ez, iv)
    jacobian_row_into(ws.fr_rows[ci + 1], foot, t2, 2, p_p, hip, a0, a1, ez, iv)
    if st_anchor[i, 3] != 0.0:
        u0 = u1 = 0.0  # dot(pad - anchor, t) as kinematics.dot sums it
        for kk in range(3):
            rel = foot[kk] - st_anchor[i, kk]
            u0 += rel * t1[kk]
            u1 += rel * t2[kk]
        fr[i, FR_U] = u0
        fr[i, FR_U + 1] = u1
    else:
        fr[i, FR_U] = 0.0
        fr[i, FR_U + 1] = 0.0


@numba.njit(cache=True, inline="always")
def _pad_on_face(i, foot, v, p_p, hip, a0, a1, ez, iv, g_par, tp, fw, ws):
    """The obstacle face of the LEM drop tests: unilateral contact 2 i + 1, a rigid wall against
    the rim of pad i while its sole is below half the face height (higher, the block's top carries
    the pad: ``terrain._terrain_at``), with Coulomb friction under the face's last normal force fw,
    regularised (implicit while slow)."""
    nv = v.shape[0]
    d_sole = g_par[G_PAD_SOLE]
    r_pad = g_par[G_PAD_RADIUS]
    nw = tp[TP_WALL_NORMAL:TP_WALL_NORMAL + 3]
    dist = 0.0  # dot(foot - wall point, nw) as kinematics.dot sums it
    for kk in range(3):
        dist += (foot[kk] - tp[TP_WALL_POINT + kk]) * nw[kk]
    above_ramp = dot(foot, tp[TP_RAMP_NORMAL:TP_RAMP_NORMAL + 3]) - d_sole
    if not (dist > -r_pad and above_ramp < 0.5 * tp[TP_WALL_HEIGHT]):
        return
    contacts = ws.contacts
    cw = 2 * i + 1
    jw = ws.c_rows[cw]
    jacobian_row_into(jw, foot, nw, 2, p_p, hip, a0, a1, ez, iv)
    contacts[CT_GAP, cw] = dist - r_pad
    contacts[CT_K, cw] = g_par[G_K_N]
    contacts[CT_C, cw] = g_par[G_C_N]
    contacts[CT_USED, cw] = 1.0
    contacts[CT_ON, cw] = 1.0 if contacts[CT_GAP, cw] + g_par[G_DT] * dot(jw, v) < 0.0 else 0.0
    if not fw > 0.0:
        return
    mu = g_par[G_MU]
    v_reg_wall = g_par[G_V_REG_WALL]
    tau = ws.vecs[WV_TAU]
    dmat = ws.mats[WM_D]
    jt = ws.vecs[WV_ROW_A]
    tangent_basis_into(ws.v3[W3_T1], ws.v3[W3_T2], nw)
    for tk in (W3_T1, W3_T2):
        jacobian_row_into(jt, foot, ws.v3[tk], 2, p_p, hip, a0, a1, ez, iv)
        vt = dot(jt, v)
        scale = max(abs(vt), v_reg_wall)
        f_t = mu * fw * vt / scale
        for a in range(nv):
            tau[a] -= f_t * jt[a]
        if abs(vt) < v_reg_wall:
            for a in range(nv):
                if jt[a] != 0.0:
                    for b in range(nv):
                        dmat[a, b] += mu * fw / v_reg_wall * jt[a] * jt[b]


@numba.njit(cache=True, inline="always")
def _pad_speed(v, foot, p_p, hip, a0, a1, ez, iv):
    """Speed [m s-1] of a pad joint: v_o + w x r + u0 a0 x d + u1 a1 x d + sdot e_z (r from the
    platform origin, d from the hip)."""
    r0, r1, r2 = foot[0] - p_p[0], foot[1] - p_p[1], foot[2] - p_p[2]
    d0, d1, d2 = foot[0] - hip[0], foot[1] - hip[1], foot[2] - hip[2]
    u0, u1, sd = v[iv[0]], v[iv[1]], v[iv[2]]
    vf0 = (v[3] + v[1] * r2 - v[2] * r1 + u0 * (a0[1] * d2 - a0[2] * d1) + u1 * (a1[1] * d2 - a1[2] * d1)
           + sd * ez[0])
    vf1 = (v[4] + v[2] * r0 - v[0] * r2 + u0 * (a0[2] * d0 - a0[0] * d2) + u1 * (a1[2] * d0 - a1[0] * d2)
           + sd * ez[1])
    vf2 = (v[5] + v[0] * r1 - v[1] * r0 + u0 * (a0[0] * d1 - a0[1] * d0) + u1 * (a1[0] * d1 - a1[1] * d0)
           + sd * ez[2])
    return math.sqrt(vf0 * vf0 + vf1 * vf1 + vf2 * vf2)


@numba.njit(cache=True, inline="always")
def _start_measures(out, q, r_wp, belly, tp, traw, offsets, g_par, max_pad_speed, ws):
    """Measures at the start of the step: the system COM, the stability distance (eq. 3.10), the
    ground clearance (eq. 3.11) and the fastest pad, into ``out``."""
    com = ws.v3[W3_COM]
    pads = ws.pads
    belly_w = ws.belly_w
    for kk in range(3):
        com[kk] /= g_par[G_M_TOTAL]
    out[O_DSTAB] = stability_distance_kernel(com, pads)
    # a loop, not BLAS: OpenBLAS's kernels (chosen by CPU) round differently (numerics.py)
    for k in range(belly.shape[0]):
        for kk in range(3):
            belly_w[k, kk] = (belly[k, 0] * r_wp[kk, 0] + belly[k, 1] * r_wp[kk, 1] + belly[k, 2] * r_wp[kk, 2]
                              + q[4 + kk])
    out[O_DGC] = ground_clearance_kernel(belly_w, pads, tp, traw, offsets)
    out[O_PAD_SPEED] = max_pad_speed
    out[O_COM:O_COM + 3] = com


@numba.njit(cache=True, inline="always")
def _contact_solve(m_mat, v, g_par, st_anchor, ws):
    """The linearly implicit step with active-set unilateral contacts: the theta-point velocity w
    into ``ws.vecs[WV_W]``, the contact forces into ``ws.contacts[CT_F]``; returns the number of
    linear solves.

    Pass 1 solves the step's system (``_step_system``) with the unilateral normal contacts alone
    (``solve_unilateral_into``) for this step's normal forces; then the pad friction acts with
    those normal forces (``_pad_friction``) and pass 2 solves again."""
    dt = g_par[G_DT]
    theta = g_par[G_THETA]
    a_base = ws.mats[WM_A]
    rhs_base = ws.vecs[WV_RHS_BASE]
    _step_system(m_mat, v, dt, theta, ws)
    n_solves = solve_unilateral_into(a_base, ws.mats[WM_ACTIVE], rhs_base, ws.vecs[WV_W], v, dt, theta, ws.c_rows,
                                     ws.contacts)
    _pad_friction(v, g_par, st_anchor, ws)
    return n_solves + solve_unilateral_into(a_base, ws.mats[WM_ACTIVE], rhs_base, ws.vecs[WV_W], v, dt, theta,
                                            ws.c_rows, ws.contacts)


@numba.njit(cache=True, inline="always")
def _step_system(m_mat, v, dt, theta, ws):
    """The step's system without contacts (module docstring): ``ws.mats[WM_A]`` = M / theta + dt D
    + theta dt^2 K, ``ws.vecs[WV_RHS_BASE]`` = (M / theta + dt D) v_n + dt tau_n."""
    nv = v.shape[0]
    kmat = ws.mats[WM_K]
    dmat = ws.mats[WM_D]
    a_base = ws.mats[WM_A]
    rhs_base = ws.vecs[WV_RHS_BASE]
    tau = ws.vecs[WV_TAU]
    for a in range(nv):
        acc = 0.0
        for b in range(nv):
            a_base[a, b] = m_mat[a, b] / theta + dt * dmat[a, b] + theta * dt * dt * kmat[a, b]
            acc += (m_mat[a, b] / theta + dt * dmat[a, b]) * v[b]
        rhs_base[a] = acc + dt * tau[a]


@numba.njit(cache=True, inline="always")
def _pad_friction(v, g_par, st_anchor, ws):
    """Pad friction on the ground between the two solves: the stick-slip law of ``footpad_contact``
    (eq. 3.3 with true stiction) under the normal forces of pass 1 -- an impact carries its friction
    in the step it happens (no lag) -- added to the step's system, its sticking spring implicit;
    moves or drops each pad's anchor (``st_anchor``: point, 1 while anchored)."""
    nv = v.shape[0]
    dt = g_par[G_DT]
    theta = g_par[G_THETA]
    mu = g_par[G_MU]
    k_t = g_par[G_K_T]
    c_t = g_par[G_C_T]
    rhs_base = ws.vecs[WV_RHS_BASE]
    fr = ws.fr
    f_new = ws.contacts[CT_F]
    for i in range(ws.pads.shape[0]):
        fn = f_new[2 * i]
        if fn <= 0.0 or mu <= 0.0:
            st_anchor[i, 3] = 0.0
            continue
        if st_anchor[i, 3] == 0.0:
            st_anchor[i, 0:3] = ws.pads[i]
            st_anchor[i, 3] = 1.0
            fr[i, FR_U] = 0.0
            fr[i, FR_U + 1] = 0.0
        j1 = ws.fr_rows[2 * i]
        j2 = ws.fr_rows[2 * i + 1]
        v1 = dot(j1, v)
        v2 = dot(j2, v)
        f1, f2, anc = _stick(fr[i, FR_U], fr[i, FR_U + 1], v1, v2, fn, (0.0, 0.0), mu, k_t, c_t)
        for kk in range(3):
            st_anchor[i, kk] += anc[0] * fr[i, FR_T1 + kk] + anc[1] * fr[i, FR_T2 + kk]
        for a in range(nv):
            rhs_base[a] += dt * (f1 * j1[a] + f2 * j2[a])
        if anc[0] == 0.0 and anc[1] == 0.0:  # sticking: the tangential spring-damper is implicit
            wt = theta * dt * dt * k_t + dt * c_t
            add_outer(ws.mats[WM_A], j1, j1, wt)
            add_outer(ws.mats[WM_A], j2, j2, wt)
            # f1, f2 hold -k_t u - c_t v_n; the implicit part adds -(theta dt k_t + c_t)(w - v_n)
            dc = dt * c_t
            for a in range(nv):
                rhs_base[a] += dc * (v1 * j1[a] + v2 * j2[a])


@numba.njit(cache=True, inline="always")
def _solve_measures(out, n_solves, r_wp, st_fn, st_wall, f_new):
    """Measures of the solve into ``out``: pad forces on the ground and the face (also kept as the
    next step's ``st_fn``, ``st_wall``), pads in contact, linear solves (cost diagnostics), the
    largest strokes and strut length changes (eq. 6.14-6.16) and the tilt of the thrust axis."""
    n = st_fn.shape[0]
    n_active = 0
    for i in range(n):
        st_fn[i] = f_new[2 * i]
        st_wall[i] = f_new[2 * i + 1]
        base = OUT_LEG + OUT_PER_LEG * i
        out[base + LO_F_N] = f_new[2 * i]
        out[base + LO_F_WALL] = f_new[2 * i + 1]
        out[base + LO_CONTACT] = 1.0 if f_new[2 * i] > 0.0 else 0.0
        if f_new[2 * i] > 0.0:
            n_active += 1
    out[O_N_ACTIVE] = n_active
    out[O_N_SOLVES] = n_solves
    s_max = ext_max = short_max = 0.0
    for i in range(n):
        base = OUT_LEG + OUT_PER_LEG * i
        s_max = max(s_max, out[base + LO_STROKE])
        for j in range(2):
            ext_max = max(ext_max, out[base + LO_EXT + j])
            short_max = max(short_max, -out[base + LO_EXT + j])
    out[O_TILT] = math.acos(max(-1.0, min(1.0, r_wp[2, 2])))
    out[O_STROKE_MAX] = s_max
    out[O_EXT_MAX] = ext_max
    out[O_SHORT_MAX] = short_max


@numba.njit(cache=True, inline="always")
def _filter_acceleration(out, v_new, v, g_par):
    """Platform acceleration of the step through the first-order low-pass (gravity not included)."""
    alpha = g_par[G_ALPHA_ACC]
    dt = g_par[G_DT]
    for kk in range(3):
        acc = (v_new[3 + kk] - v[3 + kk]) / dt
        out[O_ACC_VEC + kk] += alpha * (acc - out[O_ACC_VEC + kk])
    out[O_ACC] = math.sqrt(out[O_ACC_VEC] ** 2 + out[O_ACC_VEC + 1] ** 2 + out[O_ACC_VEC + 2] ** 2)


@numba.njit(cache=True, inline="always")
def _update_positions(q, w_pos, index, dt):
    """q_n+1 = q_n + dt w: the attitude quaternion by the exact rotation of the angular velocity
    w[0:3] over dt (renormalised), the platform origin and every leg joint linearly."""
    wx, wy, wz = w_pos[0], w_pos[1], w_pos[2]
    wn = math.sqrt(wx * wx + wy * wy + wz * wz)
    if wn * dt > 1e-12:
        half = 0.5 * wn * dt
        sh = math.sin(half) / wn
        dw, dx, dy, dz = math.cos(half), wx * sh, wy * sh, wz * sh
        qw, qx, qy, qz = q[0], q[1], q[2], q[3]
        q[0] = dw * qw - dx * qx - dy * qy - dz * qz
        q[1] = dw * qx + dx * qw + dy * qz - dz * qy
        q[2] = dw * qy - dx * qz + dy * qw + dz * qx
        q[3] = dw * qz + dx * qy - dy * qx + dz * qw
        norm = math.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
        for kk in range(4):
            q[kk] /= norm
    for kk in range(3):
        q[4 + kk] += dt * w_pos[3 + kk]
    for i in range(index.shape[0]):
        for kk in range(3):
            q[index[i, kk]] += dt * w_pos[index[i, 3 + kk]]


@numba.njit(cache=True)
def _advance(n_steps, x, legs, index, g_par, hc_a, br_a, soil_a, engine_a, tp, th, tgx, tgy, traw, belly, offsets,
             st_hc, st_br, st_anchor, st_fn, st_soil, st_wall, out, track):
    """Take up to ``n_steps`` steps (``_step``, in one ``Workspace``) with the equations of motion
    of ``mass_matrix``; returns (code of the last step, steps taken). The engine thrust of eq. 3.9 is set per step
    from ``engine_a`` = (enabled, F_THRUST, t_DELAY, T_D), t_0 = first contact."""
    nv = (x.shape[0] - 1) // 2  # the quaternion makes nq = nv + 1
    nq = nv + 1
    engine = EngineParams(engine_a[0] != 0.0, engine_a[1], engine_a[2], engine_a[3])
    ws = new_workspace(legs.shape[0], nv, belly.shape[0])
    frames = new_frames(legs.shape[0])
    m_sc = new_mass_scratch()
    m_mat = np.empty((nv, nv))
    cv = np.empty(nv)
    for k in range(n_steps):
        if engine.enabled:
            t0 = track[T_CONTACT]
            g_par[G_THRUST] = _thrust(track[T_STEP] * g_par[G_DT], math.inf if math.isnan(t0) else t0, engine)
        leg_frames_into(frames, x[:nq], legs, index)
        mass_matrix_and_bias_into(m_mat, cv, m_sc, x[:nq], x[nq:], legs, index, frames, g_par[G_M_PLATFORM],
                                  g_par[G_COM_PLATFORM:G_COM_PLATFORM + 3], g_par[G_I_PLATFORM:G_I_PLATFORM + 9])
        code = _step(x, m_mat, cv, frames, legs, index, g_par, hc_a, br_a, soil_a, tp, th, tgx, tgy, traw,
                     belly, offsets, st_hc, st_br, st_anchor, st_fn, st_soil, st_wall, out, track, ws)
        if code != STEP_OK:
            return code, k + 1
    return STEP_OK, n_steps


@numba.njit(cache=True)
def _track(track, out, g_par):
    """Fold this step's measures (``out``) into the run's extremes (``track``, layout T_*):
    eq. 6.12-6.16 from first contact on, the instability stop and the rest detection."""
    k = track[T_STEP]
    track[T_STEP] = k + 1.0
    dt = g_par[G_DT]
    if out[O_N_ACTIVE] > 0 and math.isnan(track[T_CONTACT]):
        track[T_CONTACT] = k * dt
    contact = not math.isnan(track[T_CONTACT])
    if contact:
        track[T_DSTAB] = min(track[T_DSTAB], out[O_DSTAB])
        track[T_DGC] = min(track[T_DGC], out[O_DGC])
        track[T_ACC] = max(track[T_ACC], out[O_ACC])
    track[T_SP] = max(track[T_SP], out[O_STROKE_MAX])
    track[T_ST] = max(track[T_ST], out[O_EXT_MAX])
    track[T_SC] = max(track[T_SC], out[O_SHORT_MAX])
    track[T_TILT] = max(track[T_TILT], out[O_TILT])
    if contact and out[O_DSTAB] < 0.0:
        return STEP_UNSTABLE
    hold = g_par[G_REST_HOLD]
    if contact and max(out[O_SPEED], out[O_PAD_SPEED]) < g_par[G_REST_SPEED] and out[O_RATE] < g_par[G_REST_RATE]:
        track[T_REST_COUNT] += 1.0
        if track[T_REST_COUNT] >= hold:
            track[T_REST] = k * dt - (hold - 1.0) * dt - track[T_CONTACT]
            return STEP_AT_REST
    else:
        track[T_REST_COUNT] = 0.0
    return STEP_OK


@numba.njit(cache=True)
def _foot_gaps(x, legs, index, g_par, tp, th, tgx, tgy):
    """Gap [m] of every pad sole above the (dilated) terrain, along the local normal."""
    n = legs.shape[0]
    q = x
    r_wp = quat_rotation(q[0], q[1], q[2], q[3])
    p_p = q[4:7].copy()
    gaps = np.zeros(n)
    for i in range(n):
        hip, r_wu, a0, a1, ez = leg_kinematics(q, legs, index, r_wp, p_p, i)
        foot = hip - (legs[i, L_LEN] - q[index[i, I_QS]]) * ez
        h, hx, hy = pad_terrain(tp, th, tgx, tgy, foot[0], foot[1], foot[2] - g_par[G_PAD_SOLE])
        nz = 1.0 / math.sqrt(hx * hx + hy * hy + 1.0)
        gaps[i] = (foot[2] - h) * nz - g_par[G_PAD_SOLE]
    return gaps


# ---------------------------------------------------------------------------------------------
# Python driver
# ---------------------------------------------------------------------------------------------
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


def simulate_touchdown(spec: LanderSpec, terrain: Terrain, initial: TouchdownConditions, soil="R",
                       gravity="L", settings: TouchdownConfig | None = None, record: bool = False,
                       mu: float | None = None) -> TouchdownResult:
    """Simulate one touchdown (see module docstring); never raises on a numerical failure.

    ``soil``: "R" rigid, "S" granular (lunar regolith under "L", quartz sand Wf34 under "E",
    ``soils.SOILS``) or a ``Soil``; ``gravity``: "L", "E" (``GRAVITY``) or m s-2; ``mu``
    overrides the spec's pad friction coefficient (``leg.footpad.friction_rigid`` / ``friction_soil``),
    e.g. for the oiled steel plate of drop test 4.
    Invalid arguments (unknown codes) raise ValueError before any simulation.
    """
    settings = settings or TouchdownConfig()
    if settings.engine == "drake":  # Drake's own simulator, the cross-check engine (drake_engine.py)
        from landsafe.touchdown.drake_engine import simulate_touchdown_drake
        return simulate_touchdown_drake(spec, terrain, initial, soil, gravity, settings, record, mu)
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
                            "axis": ("axis", np.array(["x", "y", "z"]), {"units": "1", "long_name": "world axis"}),
                            "leg": ("leg", leg, {"units": "1", "long_name": "leg number"}),
                            "strut": ("strut", strut, {"units": "1", "long_name": "secondary strut (a: +delta, b: -delta)"})})
    ds.attrs["lander"] = name
    return ds
