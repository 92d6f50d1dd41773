"""The tipping-barrier benchmark (landsafe.touchdown.validation.tipping_barrier, issue 21 item 4):
the analytic critical spin of the energy method against independent computations, and both
engines tipping just above it and coming back just below it with locked legs and held pads."""

from __future__ import annotations

import math

import numpy as np
import pytest

from landsafe.lander import leg_points, mass_properties
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.terrain import Terrain
from landsafe.touchdown.validation.pivot_energy import line_energy
from landsafe.touchdown.validation.tipping_barrier import (LOCK, _start, compliance_steps, critical_spin, locked,
                                                           planar_critical_spin, planar_tips, spin_compiled,
                                                           spin_drake, spun_state, tipping_barrier,
                                                           tipping_table)

PAD_SLIDE_MAX = 1.0e-4  # m: held pads move less than this along the slope ...
PAD_NORMAL_MAX = 5.0e-5   # m: ... and normal to it


def test_barrier_on_flat_ground_is_the_closed_form(lem4c):
    """S = 0: the 2-2 pad line lies a = r_FP cos(45 deg) from the axis, the COM h above the pad
    joints, so dh = sqrt(a^2 + h^2) - h and I_L = (I_yy + I_zz) / 2 - I_yz + m (a^2 + h^2) (the line
    runs along (0, 1, -1) / sqrt 2 in the body frame; the gripper flange makes I_yy != I_zz)."""
    mp = mass_properties(lem4c)
    joint = leg_points(lem4c)[0].footpad_joint
    a = math.hypot(joint[1], joint[2]) * math.cos(math.pi / 4.0)
    h = mp.com[0] - joint[0]
    b = tipping_barrier(lem4c, slope=0.0, gravity=9.81)
    assert b.rise == pytest.approx(math.hypot(a, h) - h, rel=1e-12)
    i_line = 0.5 * (mp.inertia[1, 1] + mp.inertia[2, 2]) - mp.inertia[1, 2]
    assert b.inertia == pytest.approx(i_line + mp.mass * (a * a + h * h), rel=1e-12)
    assert b.omega_c == pytest.approx(math.sqrt(2.0 * mp.mass * 9.81 * b.rise / b.inertia), rel=1e-12)


def test_barrier_vanishes_at_the_static_tipping_slope(lem4c):
    """The barrier closes at S* = arctan(a / h) (the 2-2 stability angle of eq. 3.10, 43 deg for
    the LEM-4C), decreases monotonically towards it, and a slope beyond it is refused."""
    mp = mass_properties(lem4c)
    joint = leg_points(lem4c)[0].footpad_joint
    s_star = math.atan(math.hypot(joint[1], joint[2]) * math.cos(math.pi / 4.0) / (mp.com[0] - joint[0]))
    omegas = [tipping_barrier(lem4c, math.radians(s)).omega_c for s in (0.0, 10.0, 20.0, 30.0, 40.0)]
    assert all(a > b for a, b in zip(omegas, omegas[1:]))
    near = tipping_barrier(lem4c, s_star - 1e-4)  # the COM 1e-4 rad short of over the line
    assert near.rise == pytest.approx(near.rho * (1.0 - math.cos(1e-4)), rel=1e-4)
    with pytest.raises(ValueError, match="static tipping angle"):
        tipping_barrier(lem4c, s_star + 1e-3)


def test_barrier_matches_the_built_plant(lem4c):
    """At the engines' start state (pose on the 20 deg slope, spun about the pad line), Drake's own
    COM, spatial inertia and momentum of the built plant (pivot_energy.line_energy) give the
    analytic I_L and E_b, and L_e = I_L omega (a rigid twist about the line)."""
    b = tipping_barrier(lem4c)
    variant = compliance_steps(lem4c)[-1]
    run = _start(variant, b, Terrain(slope=b.slope))
    omega = 0.8
    pads = spun_state(run, b, omega)
    plant, ctx = run.model.plant, run.model.context
    plant.SetPositionsAndVelocities(ctx, run.x)
    all_pads = run.model.foot_nominal @ b.attitude.T + run.x[4:7]
    l_e, _, i_e, e_rot, e_b = line_energy(plant, ctx, pads[0], pads[1], b.gravity, all_pads.mean(axis=0))
    assert i_e == pytest.approx(b.inertia, rel=1e-9)
    assert e_b == pytest.approx(b.barrier, rel=1e-9)
    assert l_e == pytest.approx(b.inertia * omega, rel=1e-9)  # + : the spin turns the COM over the line
    # the downhill pads start on the slope (gap 0) and on the line
    normal = Terrain(slope=b.slope).plane_normal
    assert abs(np.cross(pads[1] - pads[0], b.axis)).max() < 1e-12
    assert (pads - all_pads[[2, 3]]) @ normal == pytest.approx([0.0, 0.0], abs=1e-12)


def test_planar_pivot_integration_finds_the_closed_form(lem4c):
    """An integration of the planar pivot (scipy RK45) bisected on omega gives omega_c."""
    b = tipping_barrier(lem4c)
    assert planar_critical_spin(b) == pytest.approx(b.omega_c, rel=1e-5)
    assert planar_tips(b, 1.01 * b.omega_c) and not planar_tips(b, 0.99 * b.omega_c)


def test_lock_changes_only_the_compliances_and_the_ladder_ends_at_the_stated_model(lem4c):
    settings = TouchdownConfig()
    lock = locked(lem4c, settings)
    assert lock.spec.primary_absorber.stiffness == LOCK.stiffness * lem4c.primary_absorber.stiffness
    assert lock.spec.secondary_absorber.tension_c == LOCK.strength * lem4c.secondary_absorber.tension_c
    assert lock.spec.leg == lem4c.leg and lock.spec.platform == lem4c.platform  # mass properties untouched
    assert not lock.settings.strut_friction and lock.mu == LOCK.mu
    steps = compliance_steps(lem4c, settings)
    assert steps[-1].spec == lem4c and steps[-1].settings == settings
    assert steps[-1].mu == lem4c.leg.footpad.friction_rigid
    assert len({s.label for s in steps}) == len(steps)
    with pytest.raises(ValueError, match="engine"):
        critical_spin(steps[0], tipping_barrier(lem4c), engine="bullet")
    with pytest.raises(ValueError, match="drake_steps"):
        tipping_table(lem4c, drake_steps="some")


@pytest.mark.parametrize("factor, tips", [(1.03, True), (0.97, False)])
def test_compiled_engine_tips_exactly_over_the_barrier(lem4c, factor, tips):
    """Locked legs, held pads: 3 % above omega_c the lander tips over the pad line, 3 % below it
    comes back; the held pads neither slide nor sink noticeably."""
    b = tipping_barrier(lem4c)
    run = spin_compiled(compliance_steps(lem4c)[0], b, factor * b.omega_c)
    assert run.decided and not run.diverged and run.tipped is tips
    assert run.pad_slide < PAD_SLIDE_MAX and run.pad_normal < PAD_NORMAL_MAX


@pytest.mark.parametrize("factor, tips", [(1.03, True), (0.97, False)])
def test_drake_engine_tips_exactly_over_the_barrier(lem4c, factor, tips):
    """The same two runs on the Drake engine (about 20 s each)."""
    b = tipping_barrier(lem4c)
    run = spin_drake(compliance_steps(lem4c)[0], b, factor * b.omega_c, t_max=1.5)
    assert run.decided and not run.diverged and run.tipped is tips
    assert run.pad_slide < PAD_SLIDE_MAX and run.pad_normal < PAD_NORMAL_MAX
