"""Mass matrix M(q) and bias C(q, v) v of the lander plant, in the plant's own coordinates.

The equations of motion of the tree built in ``plant.py`` (floating platform; per leg an upper
tube on a universal joint and a lower tube on a prismatic joint) are

    M(q) vdot + C(q, v) v = tau,
    M = sum_b  m_b Jv_b^T Jv_b + Jw_b^T I_b Jw_b,
    C v = sum_b  Jv_b^T m_b a_b + Jw_b^T (I_b alpha_b + w_b x I_b w_b),

over the bodies b with COM velocity Jacobian Jv_b, angular velocity Jacobian Jw_b, world
inertia I_b about the COM and the velocity-product ("bias") accelerations a_b = Jvdot_b v and
alpha_b = Jwdot_b v. Velocities v are Drake's: platform angular velocity and origin velocity in
the world frame, then per leg the two universal-joint rates and the stroke rate.

Why not Drake's ``CalcMassMatrix`` / ``CalcBiasTerm`` in the loop: through the Python bindings
they cost about 12 us per step (context update, allocation), two fifths of a step, while this
kernel takes 3.7 us together with the leg frames (``kinematics.leg_frames_into``), both written
in place into per-run arrays (docs/touchdown.md), and lets the whole time loop run compiled
(``kernel._advance``).
``tests/touchdown/test_mass_matrix.py`` checks both against Drake's at random states of every
shipped lander (3 and 4 legs, cantilever and inverted tripod).
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from landsafe.touchdown.plant import I_QS, I_VS, L_CL, L_CU, L_IL, L_IU, L_ML, L_MU


@numba.njit(cache=True)
def _cross_to(out, a, b):
    """out = a x b (3-vectors), in place: this kernel runs every step, and the temporaries of
    an allocating cross product cost more than its arithmetic."""
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@numba.njit(cache=True)
def _world_inertia(out, tmp, r, a, off):
    """out = R I R^T of the row-major 3x3 inertia a[off:off + 9] given in the frame of rotation r."""
    for k in range(3):
        for c in range(3):
            tmp[k, c] = r[k, 0] * a[off + c] + r[k, 1] * a[off + 3 + c] + r[k, 2] * a[off + 6 + c]
    for k in range(3):
        for c in range(3):
            out[k, c] = tmp[k, 0] * r[c, 0] + tmp[k, 1] * r[c, 1] + tmp[k, 2] * r[c, 2]


@numba.njit(cache=True)
def _add_body(m_mat, cv, dofs, nd, jv, jw, mass, i_w, omega, a_bias, alpha_bias, work):
    """Add one body's m Jv^T Jv + Jw^T I Jw to M and Jv^T m a + Jw^T (I alpha + w x I w) to C v.

    ``dofs[:nd]`` are the generalised velocities the body's Jacobians ``jv``, ``jw`` (3 x nd used)
    have columns for; the others do not move it. ``work`` is a (3, 9) scratch array."""
    for b in range(nd):
        for k in range(3):
            work[k, b] = i_w[k, 0] * jw[0, b] + i_w[k, 1] * jw[1, b] + i_w[k, 2] * jw[2, b]
    for a in range(nd):
        for b in range(a, nd):
            val = (mass * (jv[0, a] * jv[0, b] + jv[1, a] * jv[1, b] + jv[2, a] * jv[2, b])
                   + jw[0, a] * work[0, b] + jw[1, a] * work[1, b] + jw[2, a] * work[2, b])
            m_mat[dofs[a], dofs[b]] += val
            if b != a:
                m_mat[dofs[b], dofs[a]] += val
    iw0 = i_w[0, 0] * omega[0] + i_w[0, 1] * omega[1] + i_w[0, 2] * omega[2]
    iw1 = i_w[1, 0] * omega[0] + i_w[1, 1] * omega[1] + i_w[1, 2] * omega[2]
    iw2 = i_w[2, 0] * omega[0] + i_w[2, 1] * omega[1] + i_w[2, 2] * omega[2]
    # torque terms I alpha + w x (I w)
    t0 = (i_w[0, 0] * alpha_bias[0] + i_w[0, 1] * alpha_bias[1] + i_w[0, 2] * alpha_bias[2]
          + omega[1] * iw2 - omega[2] * iw1)
    t1 = (i_w[1, 0] * alpha_bias[0] + i_w[1, 1] * alpha_bias[1] + i_w[1, 2] * alpha_bias[2]
          + omega[2] * iw0 - omega[0] * iw2)
    t2 = (i_w[2, 0] * alpha_bias[0] + i_w[2, 1] * alpha_bias[1] + i_w[2, 2] * alpha_bias[2]
          + omega[0] * iw1 - omega[1] * iw0)
    for a in range(nd):
        cv[dofs[a]] += (mass * (jv[0, a] * a_bias[0] + jv[1, a] * a_bias[1] + jv[2, a] * a_bias[2])
                        + jw[0, a] * t0 + jw[1, a] * t1 + jw[2, a] * t2)


@numba.njit(cache=True)
def _body_columns(jv, jw, r):
    """Jacobian columns of the platform's six velocities for a point at r from the platform origin
    (v = w x r + v_o: columns e_k x r, then the identity; w_b = w); the leg columns are zeroed."""
    jv[:] = 0.0
    jw[:] = 0.0
    jv[0, 1], jv[0, 2] = r[2], -r[1]
    jv[1, 0], jv[1, 2] = -r[2], r[0]
    jv[2, 0], jv[2, 1] = r[1], -r[0]
    for k in range(3):
        jv[k, 3 + k] = 1.0
        jw[k, k] = 1.0


class MassScratch(NamedTuple):
    """Scratch of ``mass_matrix_and_bias_into``, allocated once per run (``new_mass_scratch``): the
    kernel runs every step, and numba puts every temporary array on the heap."""

    jv: np.ndarray      # (3, 9): COM velocity Jacobian of a body (platform and own-leg columns)
    jw: np.ndarray      # (3, 9): its angular velocity Jacobian
    work: np.ndarray    # (3, 9): I Jw
    i_w: np.ndarray     # (3, 3): kg m2, world inertia about the COM
    tmp: np.ndarray     # (3, 3)
    vec: np.ndarray     # (9, 3): r, d, t, w_p, w_mid, w_u, alpha, a_hip, a_bias
    dofs: np.ndarray    # (9,): generalised velocities of the body's Jacobian columns


@numba.njit(cache=True)
def new_mass_scratch():
    """A ``MassScratch``."""
    return MassScratch(np.zeros((3, 9)), np.zeros((3, 9)), np.zeros((3, 9)), np.zeros((3, 3)), np.zeros((3, 3)),
                       np.zeros((9, 3)), np.zeros(9, dtype=np.int64))


@numba.njit(cache=True)
def mass_matrix_and_bias(q, v, legs, index, frames, platform_mass, platform_com, platform_inertia):
    """(M(q), C(q, v) v) of the lander plant as new arrays (``mass_matrix_and_bias_into``)."""
    nv = v.shape[0]
    m_mat = np.empty((nv, nv))
    cv = np.empty(nv)
    mass_matrix_and_bias_into(m_mat, cv, new_mass_scratch(), q, v, legs, index, frames, platform_mass, platform_com,
                              platform_inertia)
    return m_mat, cv


@numba.njit(cache=True)
def mass_matrix_and_bias_into(m_mat, cv, sc, q, v, legs, index, frames, platform_mass, platform_com,
                              platform_inertia):
    """M(q) into m_mat (nv, nv) and C(q, v) v into cv (nv,) for the lander plant (see module
    docstring), with the scratch ``sc`` (``MassScratch``).

    q, v : Drake positions (quaternion, origin, per leg q0, q1, s) and velocities; legs, index :
    ``LanderModel`` arrays; frames : ``kinematics.leg_frames(q, legs, index)``; platform_mass [kg];
    platform_com (3,) [m] in P; platform_inertia (9,) [kg m2] about the platform COM in P, row-major."""
    m_mat[:] = 0.0
    cv[:] = 0.0
    jv, jw, work, i_w, tmp, dofs = sc.jv, sc.jw, sc.work, sc.i_w, sc.tmp, sc.dofs
    r, d, t, w_p, w_mid, w_u, alpha, a_hip, a_bias = (sc.vec[0], sc.vec[1], sc.vec[2], sc.vec[3], sc.vec[4],
                                                      sc.vec[5], sc.vec[6], sc.vec[7], sc.vec[8])
    for k in range(6):
        dofs[k] = k
    r_wp, hips, r_wus, a0s, a1s, ezs = frames
    p_p = q[4:7]
    for k in range(3):
        w_p[k] = v[k]

    # platform: a = w x (w x r), alpha = 0
    for k in range(3):
        r[k] = r_wp[k, 0] * platform_com[0] + r_wp[k, 1] * platform_com[1] + r_wp[k, 2] * platform_com[2]
    _body_columns(jv, jw, r)
    _world_inertia(i_w, tmp, r_wp, platform_inertia, 0)
    _cross_to(t, w_p, r)
    _cross_to(a_bias, w_p, t)
    alpha[:] = 0.0
    _add_body(m_mat, cv, dofs, 6, jv, jw, platform_mass, i_w, w_p, a_bias, alpha, work)

    for i in range(legs.shape[0]):
        hip, r_wu, a0, a1, ez = hips[i], r_wus[i], a0s[i], a1s[i], ezs[i]
        for k in range(3):
            dofs[6 + k] = index[i, 3 + k]
        u0, u1, sdot = v[index[i, 3]], v[index[i, 4]], v[index[i, I_VS]]
        s = q[index[i, I_QS]]
        for k in range(3):
            w_mid[k] = w_p[k] + u0 * a0[k]         # intermediate frame of the universal joint
            w_u[k] = w_mid[k] + u1 * a1[k]         # both tubes (the prismatic joint does not rotate)
            r[k] = hip[k] - p_p[k]
        # d/dt a0 = w_p x a0, d/dt a1 = w_mid x a1: the rotation-rate products of the joint axes
        _cross_to(t, w_p, a0)
        _cross_to(alpha, w_mid, a1)
        for k in range(3):
            alpha[k] = u0 * t[k] + u1 * alpha[k]
        _cross_to(t, w_p, r)
        _cross_to(a_hip, w_p, t)
        for tube in range(2):
            if tube == 0:
                off, mass, i_off = L_CU, legs[i, L_MU], L_IU
            else:
                off, mass, i_off = L_CL, legs[i, L_ML], L_IL
            for k in range(3):
                d[k] = r_wu[k, 0] * legs[i, off] + r_wu[k, 1] * legs[i, off + 1] + r_wu[k, 2] * legs[i, off + 2]
                if tube == 1:
                    d[k] += s * ez[k]
                t[k] = r[k] + d[k]
            _body_columns(jv, jw, t)
            jv[0, 6] = a0[1] * d[2] - a0[2] * d[1]
            jv[1, 6] = a0[2] * d[0] - a0[0] * d[2]
            jv[2, 6] = a0[0] * d[1] - a0[1] * d[0]
            jv[0, 7] = a1[1] * d[2] - a1[2] * d[1]
            jv[1, 7] = a1[2] * d[0] - a1[0] * d[2]
            jv[2, 7] = a1[0] * d[1] - a1[1] * d[0]
            for k in range(3):
                jw[k, 6] = a0[k]
                jw[k, 7] = a1[k]
            # a = a_hip + alpha x d + w_u x (w_u x d) [+ 2 sdot w_u x e_z: the stroke slides the
            # lower tube along e_z, which turns with w_u]
            _cross_to(t, w_u, d)
            _cross_to(a_bias, w_u, t)
            _cross_to(t, alpha, d)
            for k in range(3):
                a_bias[k] += a_hip[k] + t[k]
            if tube == 1:
                for k in range(3):
                    jv[k, 8] = ez[k]
                _cross_to(t, w_u, ez)
                for k in range(3):
                    a_bias[k] += 2.0 * sdot * t[k]
            _world_inertia(i_w, tmp, r_wu, legs[i], i_off)
            _add_body(m_mat, cv, dofs, 9, jv, jw, mass, i_w, w_u, a_bias, alpha, work)
