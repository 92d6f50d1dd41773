"""The Drake engine: one touchdown simulated by Drake's ``Simulator`` (``touchdown.engine: drake``).

``simulate_touchdown_drake(spec, terrain, initial, soil, gravity, settings, record, mu)`` has the
contract of ``engines.simulate_touchdown`` (which dispatches here): same conditions, measures,
status and reason rules, and with ``record=True`` the same Dataset variables.

What is shared with the compiled loop, so that a fix there applies here:

* the initial state: the compiled run's own construction (``simulate._Run``: attitude matrix,
  body-rate convention ``C_PT`` (the thesis's signs), initial pad gap) gives the platform pose and velocity; the legs
  start deployed, moving with the platform; the pads are set level with the terrain under them;
* the measures: ``stability_distance_kernel`` (eq. 3.10) on the system COM and the pad joints,
  ``ground_clearance_kernel`` (eq. 3.11) on the spec's belly points, the same running extremes,
  instability stop and rest rule (the compiled loop's ``out`` slots folded by ``kernel._track``),
  status, reason and measures (``simulate.run_outcome``), acceleration filter and record rows
  (``_record_row``, ``_dataset``);
* the force laws, through ``AbsorberForces``.

What differs (docs/touchdown.md, "The Drake engine"): the pad is a body on a ball joint with a
hydroelastic contact patch, the contact and friction are Drake's SAP (implicit, regularised
friction), the kerb is a box (of ``Obstacle.depth``, as in the compiled loop) with a finite width, the time step is ``drake_time_step``, and the absorber
forces are explicit in the step. Diagrams are built once per (spec, terrain, g, mu, settings)
and reused with a fresh context.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.math import RollPitchYaw, RotationMatrix
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import EventStatus

from landsafe.lander.spec import LanderSpec
from landsafe.touchdown.absorber_forces import D_EXT_A, D_EXT_B, D_F_A, D_F_B, D_F_PS, D_STROKE
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.drake_diagram import LanderDiagram, build_diagram, check_supported
from landsafe.touchdown.ground_clearance import clearance_radius, footprint_offsets, ground_clearance_kernel
from landsafe.touchdown.kernel import _MAX_SPEED, STEP_AT_REST, STEP_DIVERGED, STEP_OK, STEP_UNSTABLE, _track
from landsafe.touchdown.plant import _spec_key, build_model
from landsafe.touchdown.simulate import (TouchdownConditions, TouchdownResult, _dataset, _nan_measures, _record_row,
                                         _resolve_gravity, _resolve_soil, _Run, new_track, run_outcome)
from landsafe.touchdown.slots import (G_DT, G_REST_HOLD, G_REST_RATE, G_REST_SPEED, G_SIZE, LO_CONTACT, LO_EXT, LO_F_N,
                                      LO_F_PS, LO_F_SEC, LO_F_WALL, LO_PAD, LO_STROKE, O_ACC, O_ACC_VEC, O_COM, O_DGC,
                                      O_DSTAB, O_EXT_MAX, O_N_ACTIVE, O_PAD_SPEED, O_RATE, O_SHORT_MAX, O_SPEED,
                                      O_STROKE_MAX, O_TILT, OUT_LEG, OUT_PER_LEG)
from landsafe.touchdown.stability_distance import stability_distance_kernel
from landsafe.touchdown.terrain import Terrain

_CACHE: dict[tuple, LanderDiagram] = {}


def _diagram(spec: LanderSpec, terrain: Terrain, g: float, mu: float, settings: TouchdownConfig) -> LanderDiagram:
    ob = terrain.obstacle
    key = (_spec_key(spec), terrain.slope, terrain.downhill_azimuth,
           None if ob is None else (ob.distance, ob.height, ob.depth),
           g, mu, settings.drake_time_step, settings.contact_stiffness, settings.contact_damping_ratio,
           settings.strut_damping_ratio, settings.strut_friction, settings.v_reg)
    if key not in _CACHE:
        if len(_CACHE) > 16:
            _CACHE.clear()
        _CACHE[key] = build_diagram(spec, terrain, g, mu, settings)
    return _CACHE[key]


def simulate_touchdown_drake(spec: LanderSpec, terrain: Terrain, initial: TouchdownConditions, soil="R",
                             gravity="L", settings: TouchdownConfig | None = None, record: bool = False,
                             mu: float | None = None) -> TouchdownResult:
    """One touchdown on the Drake engine (module docstring); never raises on a numerical failure.

    Unknown codes, granular soil and height-field terrain raise ValueError before simulating."""
    settings = settings or TouchdownConfig()
    g_code, g = _resolve_gravity(gravity)
    soil_model = _resolve_soil(soil, g_code)
    check_supported(terrain, soil_model)
    pad = spec.leg.footpad
    mu_pad = mu if mu is not None else pad.friction_rigid
    try:
        x0 = _Run(build_model(spec), terrain, initial, None, g, settings, mu_pad).x
        built = _diagram(spec, terrain, g, mu_pad, settings)
        return _Drive(built, spec, terrain, x0, g, settings, record).run()
    except Exception as exc:  # a campaign must get a flagged sample, never an exception
        return TouchdownResult("failed", f"{type(exc).__name__}: {exc}", _nan_measures())


class _Drive:
    """One run: the simulator, the monitor that takes the measures after every step."""

    def __init__(self, built: LanderDiagram, spec: LanderSpec, terrain: Terrain, x0: np.ndarray, g: float,
                 settings: TouchdownConfig, record: bool):
        self.b = built
        self.s = settings
        self.record = record
        self.n = spec.n_legs
        self.name = spec.name
        model = build_model(spec)
        self.belly = model.belly_points
        self.total_mass = model.total_mass
        pad = spec.leg.footpad
        self.tp, _, _, _, self.traw = terrain.kernel_data(pad.radius, clearance_radius(spec.footprint_diameter / 2.0),
                                                          pad.thickness)
        self.offsets = footprint_offsets()
        self.n_ramp = terrain.plane_normal
        built.absorbers.reset()
        self.simulator = Simulator(built.diagram)
        self.root = self.simulator.get_mutable_context()
        self.pc = built.plant.GetMyMutableContextFromRoot(self.root)
        self.ac = built.absorbers.GetMyContextFromRoot(self.root)
        self._set_initial(x0, terrain)
        self.dt = built.time_step
        self.alpha = min(1.0, self.dt / settings.acceleration_filter)
        self.hold = max(1, int(round(settings.rest_hold / self.dt)))
        self.rows = []
        self.code = STEP_OK
        # The runaway bound is on the compiled loop's generalised speeds (platform, leg joints, strokes).
        # A pad's ball-joint rates are not among them: a 2.7 kg pad that slaps flat after landing on
        # its rim turns at about 100 rad/s (drop test 3 at ramp friction 0.2) without anything diverging.
        self.lander_speeds = np.ones(built.plant.num_velocities(), dtype=bool)
        for joint in built.pad_joints:
            self.lander_speeds[joint.velocity_start():joint.velocity_start() + joint.num_velocities()] = False

    def _set_initial(self, x0: np.ndarray, terrain: Terrain) -> None:
        plant = self.b.plant
        nq_c = 7 + 3 * self.n  # compiled layout: quaternion, position, 3 joints per leg
        q = plant.GetPositions(self.pc).copy()
        v = np.zeros(plant.num_velocities())
        q[0:7] = x0[0:7]
        v[0:6] = x0[nq_c:nq_c + 6]
        plant.SetPositions(self.pc, q)
        plant.SetVelocities(self.pc, v)
        # pads level with the terrain (they conform to it on their ball joints)
        r_level = RotationMatrix.MakeFromOneVector(self.n_ramp, 2)
        world = plant.world_frame()
        for joint, frame in zip(self.b.pad_joints, self.b.pad_parent_frames):
            r_wf = plant.CalcRelativeTransform(self.pc, world, frame).rotation()
            joint.set_angles(self.pc, RollPitchYaw(r_wf.inverse() @ r_level).vector())
        # the pads' angular velocity stays that of the platform (ball-joint rates 0): a rigid lander

    def run(self) -> TouchdownResult:
        s = self.s
        self.out = np.zeros(OUT_LEG + OUT_PER_LEG * self.n)
        self.track = new_track()
        # the compiled loop's run parameters that its _track reads, at this engine's time step
        self.g_par = np.zeros(G_SIZE)
        self.g_par[[G_DT, G_REST_SPEED, G_REST_RATE, G_REST_HOLD]] = [self.dt, s.rest_speed, s.rest_rate, self.hold]
        self.acc = np.zeros(3)
        self.v_prev = self.b.plant.GetVelocities(self.pc)[3:6].copy()
        self.start_xy = self.b.plant.GetPositions(self.pc)[4:6].copy()
        self.steps = 0
        self.simulator.set_monitor(self._monitor)
        self.simulator.Initialize()
        self.simulator.AdvanceTo(s.t_max)
        q = self.b.plant.GetPositions(self.pc)
        status, reason, measures = run_outcome(self.code, self.track, self.root.get_time(),
                                               RotationMatrix(_quat(q)).matrix(),
                                               float(np.linalg.norm(q[4:6] - self.start_xy)))
        result = TouchdownResult(status, reason, measures, self.root.get_time(), self.steps,
                                 final_state=self.b.plant.GetPositionsAndVelocities(self.pc).copy())
        if self.record and self.rows:
            result.timeseries = _dataset(self.rows, self.n, self.name)
        return result

    def _monitor(self, root) -> EventStatus:
        """Measures after each plant step into the compiled loop's ``out`` slots, folded by its
        ``_track``; stops the run when unstable, at rest or diverged."""
        t = root.get_time()
        if t <= 0.0:
            return EventStatus.DidNothing()
        self.steps += 1
        plant = self.b.plant
        pc = self.pc
        x = plant.GetPositionsAndVelocities(pc)
        nq = plant.num_positions()
        v = x[nq:]
        if not np.all(np.isfinite(x)) or np.max(np.abs(v[self.lander_speeds])) > _MAX_SPEED:
            self.code = STEP_DIVERGED
            return EventStatus.ReachedTermination(self.b.diagram, "diverged")
        q = x[:nq]
        r_wp = plant.EvalBodyPoseInWorld(pc, self.b.platform).rotation().matrix()
        pads = np.array([plant.EvalBodyPoseInWorld(pc, b).translation() for b in self.b.pads])
        com = plant.CalcCenterOfMassPositionInWorld(pc)
        acc = (v[3:6] - self.v_prev) / self.dt
        self.acc += self.alpha * (acc - self.acc)
        self.v_prev = v[3:6].copy()
        diag = self.b.absorbers.diagnostics(self.ac)
        f_ground, f_kerb = self._pad_forces()
        out = self.out
        out[O_DSTAB] = stability_distance_kernel(com, pads)
        out[O_DGC] = ground_clearance_kernel(self.belly @ r_wp.T + q[4:7], pads, self.tp, self.traw, self.offsets)
        out[O_ACC_VEC:O_ACC_VEC + 3] = self.acc
        out[O_ACC] = float(np.linalg.norm(self.acc))
        out[O_PAD_SPEED] = self._pad_speed()
        out[O_N_ACTIVE] = np.count_nonzero((f_ground > 0.0) | (f_kerb > 0.0))
        out[O_COM:O_COM + 3] = com
        out[O_TILT] = math.acos(max(-1.0, min(1.0, r_wp[2, 2])))
        ext = diag[:, [D_EXT_A, D_EXT_B]]
        out[O_STROKE_MAX] = max(0.0, float(diag[:, D_STROKE].max()))
        out[O_EXT_MAX] = max(0.0, float(ext.max()))
        out[O_SHORT_MAX] = max(0.0, float(-ext.min()))
        out[O_SPEED] = math.sqrt(v[3:6] @ v[3:6])
        out[O_RATE] = math.sqrt(v[0:3] @ v[0:3])
        legs = out[OUT_LEG:].reshape(self.n, OUT_PER_LEG)
        legs[:, LO_STROKE] = diag[:, D_STROKE]
        legs[:, LO_F_PS] = diag[:, D_F_PS]
        legs[:, LO_EXT] = diag[:, D_EXT_A]
        legs[:, LO_EXT + 1] = diag[:, D_EXT_B]
        legs[:, LO_F_SEC] = diag[:, D_F_A]
        legs[:, LO_F_SEC + 1] = diag[:, D_F_B]
        legs[:, LO_F_N] = f_ground
        legs[:, LO_F_WALL] = f_kerb
        legs[:, LO_PAD:LO_PAD + 3] = pads
        legs[:, LO_CONTACT] = f_ground > 0.0
        self.code = _track(self.track, out, self.g_par)
        if self.record and (self.steps - 1) % self.s.record_every == 0:
            # the compiled layout's [q; v] head: quaternion, platform origin, then w, v of the platform
            self.rows.append(_record_row(t - self.dt, np.concatenate([x[:7], x[nq:nq + 6]]), 7, out, self.n))
        if self.code == STEP_UNSTABLE:
            return EventStatus.ReachedTermination(self.b.diagram, "unstable")
        if self.code == STEP_AT_REST:
            return EventStatus.ReachedTermination(self.b.diagram, "at rest")
        return EventStatus.DidNothing()

    def _pad_speed(self) -> float:
        """Fastest pad joint [m/s]."""
        plant = self.b.plant
        return max(float(np.linalg.norm(plant.EvalBodySpatialVelocityInWorld(self.pc, b).translational()))
                   for b in self.b.pads)

    def _pad_forces(self):
        """Per pad: normal force on the ground and force magnitude on the kerb [N] (last step)."""
        results = self.b.plant.get_contact_results_output_port().Eval(self.pc)
        f_ground = np.zeros(self.n)
        f_kerb = np.zeros(self.n)
        kind = self.b.geometry_kind
        for k in range(results.num_hydroelastic_contacts()):
            info = results.hydroelastic_contact_info(k)
            surface = info.contact_surface()
            self._add(kind, surface.id_M(), surface.id_N(), info.F_Ac_W().translational(), f_ground, f_kerb)
        for k in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(k)
            pair = info.point_pair()
            self._add(kind, pair.id_A, pair.id_B, info.contact_force(), f_ground, f_kerb)
        return f_ground, f_kerb

    def _add(self, kind, id_a, id_b, force, f_ground, f_kerb):
        ka, kb = kind.get(id_a), kind.get(id_b)
        if ka is None or kb is None:
            return
        if ka[0] == "pad":
            pad, other = ka[1], kb[0]
        elif kb[0] == "pad":
            pad, other = kb[1], ka[0]
        else:
            return
        force = np.asarray(force)
        if other == "ground":  # the reported force acts on either body of the pair: take its magnitude
            f_ground[pad] += abs(float(force @ self.n_ramp))
        else:
            f_kerb[pad] += float(np.linalg.norm(force))


def _quat(q):
    from pydrake.common.eigen_geometry import Quaternion
    return Quaternion(q[0:4] / np.linalg.norm(q[0:4]))
