"""The lander's absorbers as a Drake ``LeafSystem`` for the Drake engine (``drake_engine``).

``AbsorberForces`` reads the plant state and applies, every plant step, the same pure force laws
the compiled loop (``kernel._step``) calls:

* the staged honeycomb of the primary strut (``honeycomb``, Table 3-2) with the structural
  damping of the loaded stack (``TouchdownConfig.strut_damping_ratio``), as a generalised force
  on the stroke coordinate of each leg's prismatic joint;
* the bending-rod secondary struts (``bending_rod``, Table 3-3): massless two-force members
  between their platform attachment and the junction on the upper (cantilever) or lower
  (inverted tripod) tube, applied as a pair of spatial forces;
* the Coulomb friction of the telescoping primary strut (``strut_friction``, eq. 3.8), pressed
  by the part of the secondary-strut forces normal to the strut axis;
* the main-engine thrust (``engine_thrust``, eq. 3.9) along the thrust axis through the
  platform origin, t_0 = first pad contact.

The plastic laws have memory (crush of the honeycomb, plastic strokes of the rods): it is the
system's discrete state, updated at the plant's period from the same state the plant steps
from, so the output force of step n and the new state both follow from (x_n, state_n). The
discrete state also carries the per-leg diagnostics of step n (stroke, forces, extensions),
which the engine reads for its measures and records.

The plant applies these forces explicitly (its contact, joint limits and joint damping are
implicit). That is stable for the absorbers' elastic stiffnesses at the engine's time step
(k_ps on the lower strut + pad: omega dt ~ 0.1 at 2.5e-4 s), but not for the viscous core of the
regularised strut friction (mu F_n / v_reg ~ 1e6 N s/m on 12 kg): the regularisation velocity of
eq. 3.8 is therefore widened to ``max(v_reg, mu F_n dt / m_lower)``, the value at which one
explicit step brings a stuck strut to rest without overshoot (docs/touchdown.md).
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import BasicVector, LeafSystem

from landsafe.touchdown.bending_rod import BendingRodParams, BendingRodState, bending_rod_force
from landsafe.touchdown.engine_thrust import EngineParams, engine_thrust
from landsafe.touchdown.honeycomb import HoneycombParams, honeycomb_force
from landsafe.touchdown.strut_friction import normal_force_on_axis, strut_friction_force

# per-leg diagnostics kept in the discrete state (one block of DIAG_PER_LEG per leg)
D_STROKE, D_F_PS, D_EXT_A, D_EXT_B, D_F_A, D_F_B = range(6)
DIAG_PER_LEG = 6


class AbsorberForces(LeafSystem):
    """Honeycomb, bending rods, strut friction and thrust of one lander (module docstring).

    ``legs``: per leg a dict with the plant's ``stroke_q``/``stroke_v`` indices, the ``knee_body``
    (upper or lower tube body), ``knee`` (junction point in that body's frame), ``sec`` ((2, 3)
    attachment points in the platform frame), ``sec_length`` (2,) deployed lengths.
    """

    def __init__(self, plant, platform, legs, hc: HoneycombParams, br: BendingRodParams, c_ps: float,
                 mu_ps: float, v_reg: float, m_lower: float, engine: EngineParams, time_step: float):
        super().__init__()
        self._plant = plant
        self._scratch = plant.CreateDefaultContext()
        self._platform = platform
        self._legs = legs
        self._hc = hc
        self._br = br
        self._c_ps = c_ps
        self._mu_ps = mu_ps
        self._v_reg = v_reg
        self._m_lower = m_lower
        self._engine = engine
        self._dt = time_step
        self._memo = None
        n = len(legs)
        self.n_legs = n
        # discrete state: [honeycomb crush (n), rod plastic strokes (n x 2 x 2), t_contact, diagnostics]
        self.i_hc = 0
        self.i_br = n
        self.i_t0 = n + 4 * n
        self.i_diag = self.i_t0 + 1
        size = self.i_diag + DIAG_PER_LEG * n
        initial = np.zeros(size)
        initial[self.i_t0] = math.inf  # no contact yet
        self._state_index = self.DeclareDiscreteState(BasicVector(initial))
        self._x_port = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self._contact_port = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(plant.get_contact_results_output_port().Allocate().get_value()))
        self.DeclareVectorOutputPort("generalized_force", plant.num_velocities(), self._calc_generalized)
        self.DeclareAbstractOutputPort("spatial_forces", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
                                       self._calc_spatial)
        self.DeclarePeriodicDiscreteUpdateEvent(time_step, 0.0, self._update)

    # -- the laws at (x_n, state_n) ----------------------------------------------------------
    def _evaluate(self, context):
        """(generalised force (nv), spatial forces, new discrete state) at this context.

        The simulator evaluates this system's update after the plant's step, on the new plant
        state x_n+1, and the outputs for the next step on the same x_n+1 with the updated
        memory; the laws' return maps are idempotent (a state they return maps to itself), so
        both give the same forces and the laws run once per plant state."""
        x = self._x_port.Eval(context)
        d = context.get_discrete_state(self._state_index).get_value()
        key = x.tobytes()
        if self._memo is not None and self._memo[0] == key:
            return self._memo[1]
        result = self._laws(context, x, d)
        self._memo = (key, result)
        return result

    def _laws(self, context, x, d):
        plant = self._plant
        new = d.copy()
        nq = plant.num_positions()
        q, v = x[:nq], x[nq:]
        plant.SetPositions(self._scratch, q)
        tau = np.zeros(plant.num_velocities())
        x_wp = plant.EvalBodyPoseInWorld(self._scratch, self._platform)
        r_wp = x_wp.rotation().matrix()
        p_wo = x_wp.translation()
        platform_force = np.zeros(3)
        platform_torque = np.zeros(3)
        spatial = []
        for i, leg in enumerate(self._legs):
            s = q[leg["stroke_q"]]
            sdot = v[leg["stroke_v"]]
            f_ps, crush = honeycomb_force(s, d[self.i_hc + i], self._hc)
            new[self.i_hc + i] = crush
            gen = -f_ps
            if f_ps > 0.0 and self._c_ps > 0.0:
                gen -= self._c_ps * sdot
            x_wk = plant.EvalBodyPoseInWorld(self._scratch, leg["knee_body"])
            knee = x_wk.multiply(leg["knee"])
            ez = plant.EvalBodyPoseInWorld(self._scratch, leg["upper_body"]).rotation().matrix()[:, 2]
            f_on_knee = np.zeros(3)
            diag = self.i_diag + DIAG_PER_LEG * i
            for j in range(2):
                att = p_wo + r_wp @ leg["sec"][j]
                delta = knee - att
                length = math.sqrt(delta @ delta)
                e = delta / length
                ext = length - leg["sec_length"][j]
                k = self.i_br + 4 * i + 2 * j
                f_b, st = bending_rod_force(ext, BendingRodState(d[k], d[k + 1]), self._br)
                new[k], new[k + 1] = st
                f_on_knee -= f_b * e  # tension pulls the junction towards the attachment
                platform_force += f_b * e
                platform_torque += _cross(att - p_wo, f_b * e)
                new[diag + D_EXT_A + j] = ext
                new[diag + D_F_A + j] = f_b
            if self._mu_ps > 0.0:
                f_n = normal_force_on_axis(*f_on_knee, *ez)
                v_reg = max(self._v_reg, self._mu_ps * f_n * self._dt / self._m_lower)
                gen += strut_friction_force(sdot, f_n, self._mu_ps, v_reg)
            tau[leg["stroke_v"]] += gen
            spatial.append(_spatial_force(leg["knee_body"], leg["knee"], np.zeros(3), f_on_knee))
            new[diag + D_STROKE] = s
            new[diag + D_F_PS] = f_ps
        t0 = d[self.i_t0]
        if not math.isfinite(t0):
            contacts = self._contact_port.Eval(context)
            if contacts.num_point_pair_contacts() + contacts.num_hydroelastic_contacts() > 0:
                new[self.i_t0] = t0 = context.get_time()
        thrust = engine_thrust(context.get_time(), t0, self._engine)
        if thrust != 0.0:
            platform_force += thrust * r_wp[:, 2]
        spatial.append(_spatial_force(self._platform, np.zeros(3), platform_torque, platform_force))
        return tau, spatial, new

    def _calc_generalized(self, context, output):
        output.SetFromVector(self._evaluate(context)[0])

    def _calc_spatial(self, context, output):
        output.set_value(self._evaluate(context)[1])

    def _update(self, context, discrete_state):
        discrete_state.get_mutable_vector(self._state_index).SetFromVector(self._evaluate(context)[2])

    def reset(self) -> None:
        """Forget the memo of the last evaluation (a new run starts from a new context)."""
        self._memo = None

    # -- reading the state ---------------------------------------------------------------------
    def diagnostics(self, context) -> np.ndarray:
        """(n, DIAG_PER_LEG) per-leg stroke, honeycomb force, rod extensions and forces of the
        last step (layout D_*)."""
        d = context.get_discrete_state(self._state_index).get_value()
        return d[self.i_diag:].reshape(self.n_legs, DIAG_PER_LEG)

    def contact_time(self, context) -> float:
        """Time of the first pad contact [s] (inf before it)."""
        return float(context.get_discrete_state(self._state_index).get_value()[self.i_t0])


def _spatial_force(body, point_in_body, torque_w, force_w) -> ExternallyAppliedSpatialForce:
    f = ExternallyAppliedSpatialForce()
    f.body_index = body.index()
    f.p_BoBq_B = np.asarray(point_in_body, dtype=float)
    f.F_Bq_W = SpatialForce(np.asarray(torque_w, dtype=float), np.asarray(force_w, dtype=float))
    return f


def _cross(a, b) -> np.ndarray:
    """a x b of 3-vectors (numpy's cross costs ~30 us a call at this size)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])
