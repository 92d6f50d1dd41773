"""Kinematics kernels of the lander plant (``plant.py``), compiled with numba for the step loop.

Rotation of a unit quaternion, the leg chain of every leg (universal joint at the primary
attachment, prismatic stroke along the strut axis) and the generalised-velocity (Jacobian) row
of a point on the platform, an upper tube or a lower tube. ``tests/touchdown/test_plant.py``
checks each against the Drake plant. Scalar loops rather than numpy products on 3-vectors:
at this size numba's matmul and the temporaries cost more than the arithmetic.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from landsafe.touchdown.plant import I_Q0, I_Q1, L_HIP, L_RPF


@numba.njit(cache=True)
def quat_rotation_into(r, w, x, y, z):
    """r = the rotation matrix of the unit quaternion (w, x, y, z)."""
    r[0, 0] = 1 - 2 * (y * y + z * z)
    r[0, 1] = 2 * (x * y - w * z)
    r[0, 2] = 2 * (x * z + w * y)
    r[1, 0] = 2 * (x * y + w * z)
    r[1, 1] = 1 - 2 * (x * x + z * z)
    r[1, 2] = 2 * (y * z - w * x)
    r[2, 0] = 2 * (x * z - w * y)
    r[2, 1] = 2 * (y * z + w * x)
    r[2, 2] = 1 - 2 * (x * x + y * y)


@numba.njit(cache=True)
def quat_rotation(w, x, y, z):
    """Rotation matrix of the unit quaternion (w, x, y, z) (``quat_rotation_into``)."""
    r = np.empty((3, 3))
    quat_rotation_into(r, w, x, y, z)
    return r


@numba.njit(cache=True)
def dot(a, b):
    """a . b of two equal-length vectors."""
    acc = 0.0
    for k in range(a.shape[0]):
        acc += a[k] * b[k]
    return acc


@numba.njit(cache=True)
def place_into(out, origin, r, a, off):
    """out = origin + r @ a[off:off + 3] for a 3x3 r (a body-frame offset placed in the world; no
    BLAS call for a 3-vector). ``out`` may be ``origin``."""
    for k in range(3):
        out[k] = origin[k] + (r[k, 0] * a[off] + r[k, 1] * a[off + 1] + r[k, 2] * a[off + 2])


@numba.njit(cache=True)
def leg_kinematics_into(hip, r_wu, a0, a1, ez, q, legs, index, r_wp, p_p, i):
    """World hip point, upper-tube rotation, universal axes a0, a1 and strut axis e_z of leg i,
    written into the given arrays.

    Scalar loops rather than 3x3 numpy products: at this size numba's matmul and the temporaries
    cost more than the arithmetic (this runs for every leg in every step)."""
    c0, s0 = math.cos(q[index[i, I_Q0]]), math.sin(q[index[i, I_Q0]])
    c1, s1 = math.cos(q[index[i, I_Q1]]), math.sin(q[index[i, I_Q1]])
    for k in range(3):
        hip[k] = (p_p[k] + r_wp[k, 0] * legs[i, L_HIP] + r_wp[k, 1] * legs[i, L_HIP + 1]
                  + r_wp[k, 2] * legs[i, L_HIP + 2])
        # row k of R_WF (the leg's fixed frame), then of R_WU = R_WF R_x(q0) R_y(q1)
        f0 = r_wp[k, 0] * legs[i, L_RPF] + r_wp[k, 1] * legs[i, L_RPF + 3] + r_wp[k, 2] * legs[i, L_RPF + 6]
        f1 = r_wp[k, 0] * legs[i, L_RPF + 1] + r_wp[k, 1] * legs[i, L_RPF + 4] + r_wp[k, 2] * legs[i, L_RPF + 7]
        f2 = r_wp[k, 0] * legs[i, L_RPF + 2] + r_wp[k, 1] * legs[i, L_RPF + 5] + r_wp[k, 2] * legs[i, L_RPF + 8]
        wi1 = c0 * f1 + s0 * f2
        wi2 = -s0 * f1 + c0 * f2
        r_wu[k, 0] = c1 * f0 - s1 * wi2
        r_wu[k, 1] = wi1
        r_wu[k, 2] = s1 * f0 + c1 * wi2
        a0[k] = f0
        a1[k] = wi1
        ez[k] = r_wu[k, 2]


@numba.njit(cache=True)
def leg_kinematics(q, legs, index, r_wp, p_p, i):
    """(hip, R_WU, a0, a1, e_z) of leg i as new arrays (``leg_kinematics_into``)."""
    hip, r_wu, a0, a1, ez = np.empty(3), np.empty((3, 3)), np.empty(3), np.empty(3), np.empty(3)
    leg_kinematics_into(hip, r_wu, a0, a1, ez, q, legs, index, r_wp, p_p, i)
    return hip, r_wu, a0, a1, ez


@numba.njit(cache=True)
def new_frames(n):
    """Arrays for the leg frames of an n-legged lander: (R_WP, hips, R_WU, a0, a1, e_z), shapes
    (3, 3), (n, 3), (n, 3, 3), (n, 3), (n, 3), (n, 3)."""
    return (np.empty((3, 3)), np.empty((n, 3)), np.empty((n, 3, 3)), np.empty((n, 3)), np.empty((n, 3)),
            np.empty((n, 3)))


@numba.njit(cache=True)
def leg_frames_into(frames, q, legs, index):
    """The platform rotation and every leg's ``leg_kinematics`` at positions q, written into
    ``frames`` (``new_frames``); a step computes them once for its mass matrix and its force laws."""
    r_wp, hips, r_wus, a0s, a1s, ezs = frames
    quat_rotation_into(r_wp, q[0], q[1], q[2], q[3])
    p_p = q[4:7]
    for i in range(legs.shape[0]):
        leg_kinematics_into(hips[i], r_wus[i], a0s[i], a1s[i], ezs[i], q, legs, index, r_wp, p_p, i)


@numba.njit(cache=True)
def leg_frames(q, legs, index):
    """The leg frames at positions q as new arrays (``new_frames``, ``leg_frames_into``)."""
    frames = new_frames(legs.shape[0])
    leg_frames_into(frames, q, legs, index)
    return frames


@numba.njit(cache=True)
def jacobian_row_into(row, p, e, body, p_p, hip, a0, a1, ez, iv):
    """row = e^T J(p), the generalised-velocity row of point p on body (0 platform, 1 upper tube,
    2 lower tube of the leg with velocity indices iv), written into ``row`` (zeroed first)."""
    row[:] = 0.0
    r0, r1, r2 = p[0] - p_p[0], p[1] - p_p[1], p[2] - p_p[2]
    row[0] = r1 * e[2] - r2 * e[1]
    row[1] = r2 * e[0] - r0 * e[2]
    row[2] = r0 * e[1] - r1 * e[0]
    row[3] = e[0]
    row[4] = e[1]
    row[5] = e[2]
    if body >= 1:
        d0, d1, d2 = p[0] - hip[0], p[1] - hip[1], p[2] - hip[2]
        row[iv[0]] = ((a0[1] * d2 - a0[2] * d1) * e[0] + (a0[2] * d0 - a0[0] * d2) * e[1]
                      + (a0[0] * d1 - a0[1] * d0) * e[2])
        row[iv[1]] = ((a1[1] * d2 - a1[2] * d1) * e[0] + (a1[2] * d0 - a1[0] * d2) * e[1]
                      + (a1[0] * d1 - a1[1] * d0) * e[2])
        if body == 2:
            row[iv[2]] = ez[0] * e[0] + ez[1] * e[1] + ez[2] * e[2]


@numba.njit(cache=True)
def jacobian_row(nv, p, e, body, p_p, hip, a0, a1, ez, iv):
    """e^T J(p) as a new array of length nv (``jacobian_row_into``)."""
    row = np.zeros(nv)
    jacobian_row_into(row, p, e, body, p_p, hip, a0, a1, ez, iv)
    return row


@numba.njit(cache=True)
def tangent_basis_into(t1, t2, n):
    """Orthonormal tangents (t1, t2) of the unit normal n, written into t1, t2: t1 = n x e (e the
    world x or y axis, the one far from n, normalised), t2 = n x t1."""
    if abs(n[0]) < 0.9:  # n x (1, 0, 0)
        t1[0], t1[1], t1[2] = 0.0, n[2], -n[1]
    else:                # n x (0, 1, 0)
        t1[0], t1[1], t1[2] = -n[2], 0.0, n[0]
    norm = math.sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2])
    for k in range(3):
        t1[k] /= norm
    t2[0] = n[1] * t1[2] - n[2] * t1[1]
    t2[1] = n[2] * t1[0] - n[0] * t1[2]
    t2[2] = n[0] * t1[1] - n[1] * t1[0]
