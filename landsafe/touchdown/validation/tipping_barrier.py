"""Tipping barrier: a benchmark with a known answer for both touchdown engines (issue 21, item 4).

A lander stands on a rigid slope of angle S in the 2-2 mode (Phi = -45 deg: legs 1, 2 downhill),
aligned with it (body axis along the slope normal), with locked legs and held pads, and is given
an initial spin omega about the line through its two downhill pad joints. Thesis 3.4.1 (the
energy method of the Apollo-era stability boundaries): it tips over that line exactly when its
rotational energy exceeds the barrier,

    1/2 I_L omega_c^2 = m g dh,     dh = rho - r_perp . z,     I_L = e . I_COM . e + m rho^2,

with e the unit vector along the pad line (horizontal: the line runs across the slope), r_perp
the COM's offset perpendicular to it (|r_perp| = rho), z the vertical: dh is the rise of the COM
from its start until it is vertically above the line, I_L the inertia about the line (parallel
axis). :func:`tipping_barrier` evaluates it from the spec's own mass properties and pad geometry
(``landsafe.lander.mass_properties``, ``leg_points``); :func:`planar_critical_spin` checks it by
integrating the planar pivot I_L phi'' = m g rho sin(phi) and bisecting on omega.

The engines then run the same start: the pose on the slope with the lowest pad sole on it (gap
0), every body moving as one rigid body with the twist omega e about the pad line (joint rates
0). A run *tips* when the stability distance (eq. 3.10) turns negative, the engines' own
instability stop; it *comes back* when the rate about the line turns negative.
:func:`critical_spin` brackets and bisects on omega. "Locked legs" and "held pads" are
expressed with what spec and config already allow (:data:`LOCK`): primary and secondary strut
stiffness x ``LOCK.stiffness``, crush and yield forces x ``LOCK.strength``, no strut friction,
pad contact and stick stiffness x ``LOCK.contact``, pad friction ``LOCK.mu``. The compliances are
given back one at a time (:func:`compliance_steps`) and each step's critical spin is tabled by
``python -m landsafe.bench validation --tipping`` (docs/touchdown.md, "Tipping barrier").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from landsafe.lander import leg_points, mass_properties
from landsafe.lander.spec import LanderSpec
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.plant import C_PB, build_model
from landsafe.touchdown.kernel import STEP_AT_REST, STEP_DIVERGED, STEP_OK, STEP_UNSTABLE
from landsafe.touchdown.simulate import TouchdownConditions, _Run, attitude_angles, attitude_matrix
from landsafe.touchdown.slots import LO_PAD, OUT_LEG, OUT_PER_LEG, T_SP
from landsafe.touchdown.soils import GRAVITY
from landsafe.touchdown.terrain import Terrain

ROLL_2_2 = math.radians(-45.0)
"""rad: the 2-2 mode of Table 4-2 (legs 1, 2 downhill, SPEC-INDEX)."""
SLOPE = math.radians(20.0)
"""rad: the ramp of drop test 2 (Table 4-2), so the barrier compares with its leading impact."""
DOWNHILL_PADS = (0, 1)
"""Leg indices of the pivot line in the 2-2 mode (legs 1, 2)."""
CHUNK = 10
"""Steps of the compiled engine between two checks of the tip / come-back decision."""


@dataclass(frozen=True)
class Lock:
    """Factors that lock the legs and hold the pads (spec / config values only, no kernel branch).

    Chosen so that the locked lander is rigid to < 0.1 mm under its weight and the Drake engine's
    explicit absorber forces stay resolved at its 0.25 ms step (k_ps x 10: 2.3 kHz with the lower
    strut and pad mass, omega dt = 0.35)."""

    stiffness: float = 10.0    # k_ps, k_ss (and so the strut damping, a ratio of critical)
    strength: float = 1.0e3    # honeycomb crush forces, bending-rod yield forces (never reached)
    contact: float = 10.0      # pad normal penalty / hydroelastic stiffness and tangential stick stiffness
    mu: float = 5.0            # pad friction: far above what the pivot demands (tan of the reaction's angle)


LOCK = Lock()


@dataclass(frozen=True)
class TippingBarrier:
    """The analytic barrier of a lander on the slope (SI; module docstring)."""

    slope: float          # S [rad]
    gravity: float        # g [m s-2]
    mass: float           # m [kg]
    rho: float            # COM distance from the pad line [m]
    height: float         # COM height above the pad line at the start [m]
    rise: float           # dh = rho - height [m]
    inertia: float        # I_L about the pad line [kg m2]
    barrier: float        # E_b = m g dh [J]
    omega_c: float        # critical spin [rad s-1]
    pad_a: np.ndarray     # pad joint of the first downhill leg, world [m] (platform origin at 0)
    pad_b: np.ndarray     # ... of the second
    axis: np.ndarray      # unit vector along the line, oriented so that +omega tips downhill
    attitude: np.ndarray  # R_WP of the start pose

    @property
    def angular_momentum(self) -> float:
        """L_c = I_L omega_c [N m s]: the angular momentum about the line that tipping needs."""
        return self.inertia * self.omega_c


def start_attitude(slope: float, roll: float = ROLL_2_2) -> np.ndarray:
    """R_WP of a lander aligned with a slope descending towards +x: the level attitude of ``roll``
    tilted by S about world +y (which takes z to the plane normal (sin S, 0, cos S))."""
    c, s = math.cos(slope), math.sin(slope)
    tilt = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return tilt @ attitude_matrix(roll, 0.0, 0.0)


def tipping_barrier(spec: LanderSpec, slope: float = SLOPE, gravity: float = GRAVITY["E"],
                    roll: float = ROLL_2_2, pads: tuple[int, int] = DOWNHILL_PADS) -> TippingBarrier:
    """The barrier and the critical spin of ``spec`` on ``slope`` [rad] (module docstring).

    Parameters
    ----------
    spec : the lander; its deployed, unstroked mass properties and pad joints (landsafe.lander).
    slope : S [rad], 0 <= S below the static tipping angle.
    gravity : g [m s-2] (Earth: the drop tests).
    roll, pads : the orientation and the two downhill legs (indices) of the pivot line.

    Returns
    -------
    TippingBarrier with omega_c = sqrt(2 m g dh / I_L).
    """
    if not 0.0 <= slope < math.radians(60.0):
        raise ValueError(f"slope must be in [0, 60) deg, got {math.degrees(slope)!r} deg")
    mp = mass_properties(spec)
    r_wb = start_attitude(slope, roll) @ C_PB
    com = r_wb @ mp.com
    joints = [r_wb @ np.asarray(leg_points(spec)[i].footpad_joint) for i in pads]
    e = (joints[1] - joints[0]) / np.linalg.norm(joints[1] - joints[0])
    r = com - joints[0]
    r_perp = r - (r @ e) * e
    rho = float(np.linalg.norm(r_perp))
    z = np.array([0.0, 0.0, 1.0])
    height = float(r_perp @ z)  # e is horizontal (the line runs across the slope), so z is normal to it
    # orient e so that omega e moves the COM outwards (downhill, +x) over the line
    if np.cross(e, r_perp)[0] < 0.0:
        e = -e
    i_l = float(e @ (r_wb @ mp.inertia @ r_wb.T) @ e) + mp.mass * rho * rho
    rise = rho - height
    if r_perp[0] >= 0.0:  # the COM is not uphill of the line: no barrier
        raise ValueError(f"slope {math.degrees(slope):.2f} deg is past the static tipping angle: the COM is "
                         "already over the pad line")
    barrier = mp.mass * gravity * rise
    return TippingBarrier(slope, gravity, mp.mass, rho, height, rise, i_l, barrier,
                          math.sqrt(2.0 * barrier / i_l), joints[0], joints[1], e, start_attitude(slope, roll))


def planar_tips(barrier: TippingBarrier, omega: float, t_max: float = 20.0) -> bool:
    """Whether the planar rigid pivot I_L phi'' = m g rho sin(phi) started at the COM's angle
    phi_0 = -acos(height / rho) from the vertical with phi' = omega reaches phi = 0 (the COM over
    the line) before phi' turns negative (scipy's RK45, events; an independent check of eq. of
    :func:`tipping_barrier`)."""
    b = barrier
    k = b.mass * b.gravity * b.rho / b.inertia

    def rhs(_, y):
        return [y[1], k * math.sin(y[0])]

    def over(_, y):
        return y[0]

    def back(_, y):
        return y[1]

    over.terminal = back.terminal = True
    back.direction = -1.0
    sol = solve_ivp(rhs, (0.0, t_max), [-math.acos(b.height / b.rho), omega], events=(over, back),
                    rtol=1e-10, atol=1e-12)
    return sol.t_events[0].size > 0


def planar_critical_spin(barrier: TippingBarrier, rel_tol: float = 1e-6) -> float:
    """Critical spin of the planar pivot by bisection on :func:`planar_tips` [rad s-1]."""
    lo, hi = 0.0, 2.0 * barrier.omega_c + 1.0
    while hi - lo > rel_tol * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if planar_tips(barrier, mid) else (mid, hi)
    return 0.5 * (lo + hi)


# ---------------------------------------------------------------------------------------------
# the engines' runs
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Variant:
    """One model of the compliance ladder: a spec, numerical settings and a pad friction."""

    label: str
    spec: LanderSpec
    settings: TouchdownConfig
    mu: float


@dataclass(frozen=True)
class SpinRun:
    """Outcome of one spun start (SI)."""

    omega: float          # initial spin [rad s-1]
    tipped: bool          # the stability distance went negative (True) / the rate about the line did (False)
    decided: bool         # one of the two happened before t_max
    diverged: bool        # the engine flagged the run as failed (non-finite or runaway state)
    time: float           # when [s]
    pad_slide: float      # largest downhill-pad joint displacement along the slope [m] (compiled: every
                          # CHUNK steps)
    pad_normal: float     # largest downhill-pad joint displacement normal to the slope, sink or lift [m]
    max_stroke: float     # largest primary stroke over the legs (the run's primary_stroke measure) [m]


def locked(spec: LanderSpec, settings: TouchdownConfig, lock: Lock = LOCK) -> Variant:
    """The locked-legs, held-pads model of ``spec`` (:class:`Lock`)."""
    prim = spec.primary_absorber
    sec = spec.secondary_absorber
    stiff_prim = prim.model_copy(update={
        "stiffness": prim.stiffness * lock.stiffness,
        "stages": [s.model_copy(update={"limit_force": s.limit_force * lock.strength}) for s in prim.stages]})
    stiff_sec = sec.model_copy(update={"stiffness": sec.stiffness * lock.stiffness,
                                       "tension_a": sec.tension_a * lock.strength,
                                       "tension_c": sec.tension_c * lock.strength,
                                       "compression_a": sec.compression_a * lock.strength})
    return Variant("locked legs, held pads", spec.model_copy(update={"primary_absorber": stiff_prim,
                                                                      "secondary_absorber": stiff_sec}),
                   settings.model_copy(update={"strut_friction": False,
                                               "contact_stiffness": settings.contact_stiffness * lock.contact,
                                               "friction_stiffness": settings.friction_stiffness * lock.contact}),
                   lock.mu)


def compliance_steps(spec: LanderSpec, settings: TouchdownConfig | None = None, mu: float | None = None,
                     lock: Lock = LOCK) -> list[Variant]:
    """The ladder from the locked model back to the stated one, one compliance at a time
    (cumulative): honeycomb elastic range (k_ps, crush still locked), honeycomb crush stages,
    bending rods (k_ss and the yield laws of Table 3-3), strut friction (eq. 3.8), pad contact
    stiffness (penalty and stick), pad friction ``mu`` (default: the spec's mu_R; the last step
    is the model as stated)."""
    settings = settings or TouchdownConfig()
    mu = spec.leg.footpad.friction_rigid if mu is None else mu
    base = locked(spec, settings, lock)
    prim = base.spec.primary_absorber
    steps = [base]

    def add(label, spec_update=None, settings_update=None, new_mu=None):
        last = steps[-1]
        steps.append(Variant(label, last.spec.model_copy(update=spec_update or {}),
                             last.settings.model_copy(update=settings_update or {}),
                             last.mu if new_mu is None else new_mu))

    add("+ honeycomb elastic range (k_ps 1x)",
        {"primary_absorber": prim.model_copy(update={"stiffness": spec.primary_absorber.stiffness})})
    add("+ honeycomb crush stages", {"primary_absorber": spec.primary_absorber})
    add("+ bending rods (k_ss, yield)", {"secondary_absorber": spec.secondary_absorber})
    add("+ strut friction (mu_PS)", settings_update={"strut_friction": settings.strut_friction})
    add("+ pad contact stiffness", settings_update={"contact_stiffness": settings.contact_stiffness,
                                                    "friction_stiffness": settings.friction_stiffness})
    add(f"+ pad friction mu {mu:g} (as stated)", new_mu=mu)
    return steps


def _start(variant: Variant, barrier: TippingBarrier, terrain: Terrain) -> _Run:
    """The compiled run at the start pose (gap 0), not yet spun."""
    phi, theta, psi = attitude_angles(barrier.attitude)
    settings = variant.settings.model_copy(update={"initial_gap": 0.0})
    return _Run(build_model(variant.spec), terrain, TouchdownConditions(roll=phi, pitch=theta, yaw=psi), None,
                barrier.gravity, settings, variant.mu)


def spun_state(run: _Run, barrier: TippingBarrier, omega: float) -> np.ndarray:
    """Set ``run.x`` to the rigid twist omega e about the downhill pad line (platform angular
    velocity omega e, its origin's velocity omega e x (origin - pad_a), joint rates 0); returns
    the pad joints of the line in the world [m]."""
    x, nq = run.x, run.model.nq
    r_wp = barrier.attitude
    origin = x[4:7]
    pads = run.model.foot_nominal[list(DOWNHILL_PADS)] @ r_wp.T + origin
    x[nq:] = 0.0
    x[nq:nq + 3] = omega * barrier.axis
    x[nq + 3:nq + 6] = omega * np.cross(barrier.axis, origin - pads[0])
    return pads


def _pad_motion(pads0: np.ndarray, pads: np.ndarray, normal: np.ndarray) -> tuple[float, float]:
    d = pads - pads0
    along = d - np.outer(d @ normal, normal)
    return float(np.linalg.norm(along, axis=1).max()), float(np.abs(d @ normal).max())


def spin_compiled(variant: Variant, barrier: TippingBarrier, omega: float, t_max: float = 4.0) -> SpinRun:
    """One spun start on the compiled engine; stops at the decision (module docstring)."""
    terrain = Terrain(slope=barrier.slope)
    run = _start(variant, barrier, terrain)
    pads0 = spun_state(run, barrier, omega)
    nq, n = run.model.nq, run.model.n_legs
    dt = variant.settings.dt
    steps = int(math.ceil(t_max / dt))
    taken, slide, normal_motion, tipped, decided, diverged = 0, 0.0, 0.0, False, False, False
    legs = list(DOWNHILL_PADS)
    while taken < steps:
        code, k = run.advance(min(CHUNK, steps - taken))
        taken += k
        pads = run.out[OUT_LEG:].reshape(n, OUT_PER_LEG)[legs, LO_PAD:LO_PAD + 3]
        s, d = _pad_motion(pads0, pads, terrain.plane_normal)
        slide, normal_motion = max(slide, s), max(normal_motion, d)
        if code == STEP_UNSTABLE:
            tipped = decided = True
            break
        if code in (STEP_DIVERGED, STEP_AT_REST) or run.x[nq:nq + 3] @ barrier.axis < 0.0:
            diverged = code == STEP_DIVERGED
            decided = not diverged
            break
    return SpinRun(omega, tipped, decided, diverged, taken * dt, slide, normal_motion, float(run.track[T_SP]))


def spin_drake(variant: Variant, barrier: TippingBarrier, omega: float, t_max: float = 4.0) -> SpinRun:
    """One spun start on the Drake engine (its ``_Drive``, the same start state), stopped at the
    decision like :func:`spin_compiled`."""
    from landsafe.touchdown.drake_engine import _diagram, _Drive
    from pydrake.systems.framework import EventStatus

    terrain = Terrain(slope=barrier.slope)
    run = _start(variant, barrier, terrain)
    pads0 = spun_state(run, barrier, omega)
    settings = variant.settings.model_copy(update={"t_max": t_max, "engine": "drake"})
    built = _diagram(variant.spec, terrain, barrier.gravity, variant.mu, settings)
    axis, normal, legs = barrier.axis, terrain.plane_normal, list(DOWNHILL_PADS)

    class Drive(_Drive):
        back = False
        slide = normal = 0.0

        def _monitor(self, root):
            status = super()._monitor(root)
            if root.get_time() <= 0.0:
                return status
            pads = self.out[OUT_LEG:].reshape(self.n, OUT_PER_LEG)[legs, LO_PAD:LO_PAD + 3]
            s, d = _pad_motion(pads0, pads, normal)
            self.slide, self.normal = max(self.slide, s), max(self.normal, d)
            if self.code == STEP_OK and self.b.plant.GetVelocities(self.pc)[0:3] @ axis < 0.0:
                self.back = True
                return EventStatus.ReachedTermination(self.b.diagram, "came back")
            return status

    drive = Drive(built, variant.spec, terrain, run.x, barrier.gravity, settings, False)
    result = drive.run()
    tipped = result.status == "unstable"
    decided = tipped or drive.back or drive.code == STEP_AT_REST
    stroke = result.measures["primary_stroke"]
    return SpinRun(omega, tipped, decided, result.status == "failed", result.simulated_time, drive.slide, drive.normal,
                   float(stroke) if math.isfinite(stroke) else math.nan)


ENGINES = {"compiled": spin_compiled, "drake": spin_drake}


@dataclass(frozen=True)
class CriticalSpin:
    """Result of the bisection: omega_crit in [lo, hi] (the highest spin that came back, the lowest
    that tipped) and the pad motion of the two bracketing runs."""

    lo: float
    hi: float
    runs: int
    undecided: int        # runs that neither tipped nor came back by t_max (counted as not tipped)
    pad_slide: float
    pad_normal: float
    max_stroke: float

    @property
    def omega(self) -> float:
        """Midpoint of the bracket [rad s-1]."""
        return 0.5 * (self.lo + self.hi)


def critical_spin(variant: Variant, barrier: TippingBarrier, engine: str = "compiled", rel_tol: float = 2e-3,
                  t_max: float = 4.0) -> CriticalSpin:
    """Bracket (from omega_c, factors of 1.1 outwards) and bisect the critical spin of ``variant``
    on ``engine`` to a bracket of ``rel_tol`` relative width. An undecided run (neither tipped nor
    back by ``t_max``) counts as not tipped; a diverged one raises (the benchmark must not pass it)."""
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {sorted(ENGINES)}, got {engine!r}")
    spin = ENGINES[engine]
    runs = []

    def tips(omega):
        r = spin(variant, barrier, omega, t_max)
        if r.diverged:
            raise RuntimeError(f"{variant.label}: the run at omega {omega:.4f} rad/s diverged on {engine}")
        runs.append(r)
        return r.tipped

    lo = hi = barrier.omega_c
    if tips(hi):
        while tips(lo := lo / 1.1):
            hi = lo
    else:
        while not tips(hi := hi * 1.1):
            lo = hi
    while hi - lo > rel_tol * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if tips(mid) else (mid, hi)
    bracket = [r for r in runs if r.omega in (lo, hi)]
    return CriticalSpin(lo, hi, len(runs), sum(not r.decided for r in runs), max(r.pad_slide for r in bracket),
                        max(r.pad_normal for r in bracket), max(r.max_stroke for r in bracket))


FRICTIONS = (0.7, 1.0, 2.0)
"""Pad friction coefficients of the benchmark's last rows (the stated model otherwise; the ladder has 0.5 and 5)."""


def tipping_table(spec: LanderSpec, drake_steps: str = "ends", settings: TouchdownConfig | None = None,
                  rel_tol: float = 2e-3) -> list[dict]:
    """One row per compliance step (:func:`compliance_steps`): the critical spin on the compiled
    engine and, for ``drake_steps`` 'ends' (the locked and the stated model), 'all' or 'none',
    on the Drake engine; then the stated model per pad friction of :data:`FRICTIONS` (compiled)."""
    if drake_steps not in ("ends", "all", "none"):
        raise ValueError(f"drake_steps must be 'ends', 'all' or 'none', got {drake_steps!r}")
    barrier = tipping_barrier(spec)
    steps = compliance_steps(spec, settings)
    rows = []
    for k, variant in enumerate(steps):
        row = {"step": variant.label, "compiled": critical_spin(variant, barrier, "compiled", rel_tol)}
        if drake_steps == "all" or (drake_steps == "ends" and k in (0, len(steps) - 1)):
            row["drake"] = critical_spin(variant, barrier, "drake", rel_tol)
        rows.append(row)
    stated = steps[-1]
    for mu in FRICTIONS:
        variant = Variant(f"stated model, pad friction mu {mu:g}", stated.spec, stated.settings, mu)
        rows.append({"step": variant.label, "compiled": critical_spin(variant, barrier, "compiled", rel_tol)})
    return rows
