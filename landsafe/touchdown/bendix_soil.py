"""Footpad contact on granular soil: modified Bendix model (thesis 3.3.2.3, eq. 3.4-3.7,
Table 3-4, Fig. 3-5/3-6, Annex A3; Witte et al. 2010).

Signature (stable; ``simulate`` calls it in the time-step loop)::

    params = SoilContactParams.build(soil, pad_radius, gravity)   # once per run
    fn, state = bendix_soil_force(depth, depth_rate, state, params)  # each step
    # start with SOIL_VIRGIN; state.branch (1-4) and state.force_ms are there to record

Change note (additive, 08:00 UTC): ``SoilContactParams`` gained a last field ``damping``
(default 0.0) and ``build(..., damping=0.0)``; existing calls are unaffected.

* ``depth``      -- s_n: depth of the pad sole below the ORIGINAL (undisturbed) surface,
  along the surface normal [m] (> 0 below it).
* ``depth_rate`` -- v_n = ds_n/dt [m/s] (> 0 penetrating).
* ``fn``         -- normal force on the pad [N] >= 0, F_n = F_ms + F_dd (eq. 3.4).

Force law (readings marked R):

* eq. 3.5: displacement drag F_dd = C_D rho A_pad v_n^2 while the pad penetrates plastically
  (branch 1). R: zero otherwise (the soil does not pull on a rising pad, and an elastically
  loaded soil is not displaced).
* eq. 3.6: strength-hardening rate k_ms = C_ms rho g A_pad. Branch 1 (penetrating): F_ms grows
  by k_ms(s) ds, k_ms evaluated at the step midpoint, with D_r(s) varying linearly from its
  surface value to its value at the reference depth (Annex A3), constant below.
* Branch 2 (v_n <= 0, F_ms > 0): elastic rebound, dF_ms = k_s ds with the confined-soil
  stiffness k_s of eq. 3.2 (E_s, nu_s; see ``soils``). Optional (not in the thesis, default
  0): a linear damping c v_n in branches 2 and 4, ``SoilContactParams.damping``; with c = 0
  an elastically supported pad oscillates on k_s for ever.
* Branch 3 (F_ms <= 0): pad separated; the depth where F_ms reached 0 is stored as the new
  (plastically deformed) surface; contact resumes when the pad goes below it (branch 1 again,
  from F_ms = 0, as Table 3-4 prescribes k_ms for any v_n > 0).
* Branch 4: at the transition 1 -> 2 (first step with ds <= 0 after loading) the force F_ms is
  compared with the static ultimate bearing capacity F_bc(s_n) of eq. 3.7 at that depth; if
  F_ms > F_bc the law "reverts to a fully elastic behaviour" for the rest of the run.
  R: fully elastic on k_s in both directions about the depth of zero force
  s_e = s_n - F_ms/k_s (continuous at the switch). Table 3-4's rate column lists k_ms for
  branch 4, but an elastic law loaded on k_ms and unloaded on k_s would not be elastic, and an
  elastic law on k_ms would return ~F_ms^2/(2 k_ms) (hundreds of J in the 3.3.2.3 drop) to the
  pad, contradicting the measured pad coming to rest (Fig. 3-7).

Increments use ds = depth - state.depth, so F_ms is exact for any step size on a virgin
loading path; the branch is chosen from the sign of ds (the mean v_n over the step).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from landsafe.touchdown.soils import Soil

# Shape factors of a circular footing (Annex A3, Craig 2004).
SHAPE_C = 1.25
SHAPE_Q = 1.20
SHAPE_GAMMA = 0.60
STANDARD_GRAVITY = 9.81  # m s-2, Annex A3 n_g = g / 9.81


class SoilContactParams(NamedTuple):
    """Precomputed soil-contact constants for one soil, pad and gravity (SI)."""

    area: float
    """Pad area projected on the surface A_pad = pi r^2 [m2]."""
    k_s: float
    """Confined-soil elastic stiffness k_s, eq. 3.2 with E_s, nu_s [N/m]."""
    rho_g_area: float
    """rho g A_pad [N m-1] (eq. 3.6 without C_ms)."""
    rho_area: float
    """rho A_pad [kg m-1] (eq. 3.5 without C_D)."""
    tan_phi: float
    """tan Phi [1]."""
    n_g: float
    """g / 9.81 [1] (Annex A3)."""
    dr_surface: float
    """Relative density at the surface [1]."""
    dr_slope: float
    """dD_r/ds between the surface and the reference depth [1/m]."""
    dr_deep: float
    """Relative density at and below the reference depth [1]."""
    reference_depth: float
    """Depth of ``dr_deep`` [m]."""
    bc_constant: float
    """A_pad (C_Nc + C_Ngamma) [N] (eq. 3.7)."""
    bc_slope: float
    """A_pad C_Nq [N/m] (eq. 3.7)."""
    damping: float = 0.0
    """Linear damping c [N s/m] added in the elastic branches 2 and 4 only (not in the thesis,
    default 0; F = F_ms + c v_n clipped at 0): lets an elastically supported pad settle."""

    @classmethod
    def build(cls, soil: Soil, pad_radius: float, gravity: float,
              damping: float = 0.0) -> "SoilContactParams":
        """Constants for ``soil`` under a flat circular pad of ``pad_radius`` [m] at ``gravity``
        [m s-2]; ``damping`` [N s/m] of the elastic branches (see the field)."""
        if pad_radius <= 0.0 or gravity <= 0.0:
            raise ValueError(f"pad_radius ({pad_radius} m) and gravity ({gravity} m s-2) must be > 0")
        area = math.pi * pad_radius * pad_radius
        k_s = 2.0 * pad_radius * soil.youngs_modulus / (1.0 - soil.poisson_ratio ** 2)  # eq. 3.2
        c_nc, c_ngamma, c_nq = bearing_capacity_coefficients(soil, 2.0 * pad_radius, gravity)
        dr_slope = (soil.relative_density_deep - soil.relative_density_surface) / soil.reference_depth
        return cls(area, k_s, soil.density * gravity * area, soil.density * area,
                   math.tan(soil.friction_angle), gravity / STANDARD_GRAVITY,
                   soil.relative_density_surface, dr_slope, soil.relative_density_deep,
                   soil.reference_depth, area * (c_nc + c_ngamma), area * c_nq, damping)


class SoilState(NamedTuple):
    """History of one pad on soil."""

    depth: float
    """Depth s_n at the previous call [m]."""
    force_ms: float
    """Mechanical-strength force F_ms [N] (the dynamic state of eq. 3.4/3.6)."""
    surface: float
    """Depth of the current soil surface under the pad [m]: 0 undisturbed; the plastic set
    after a separation (branch 3); in branch 4 the depth of zero elastic force."""
    branch: int
    """Active branch of Table 3-4 (1-4); 3 before first contact."""


SOIL_VIRGIN = SoilState(0.0, 0.0, 0.0, 3)
"""State of a pad above undisturbed soil."""


def bearing_capacity_coefficients(soil: Soil, pad_diameter: float,
                                  gravity: float) -> tuple[float, float, float]:
    """(C_Nc [Pa], C_Ngamma [Pa], C_Nq [Pa/m]) of the shallow-foundation theory (Annex A3).

    C* = 2/3 C, Phi* = arctan(2/3 tan Phi) (loose soil, Wilun 1972);
    N_q = exp(pi tan Phi*) tan^2(45 deg + Phi*/2), N_c = (N_q - 1)/tan Phi*,
    N_gamma = 2 (N_q - 1) tan Phi*; C_Nc = s_c C* N_c, C_Nq = s_q rho g N_q,
    C_Ngamma = s_gamma rho g D_pad N_gamma / 2.
    """
    tan_star = 2.0 / 3.0 * math.tan(soil.friction_angle)
    phi_star = math.atan(tan_star)
    n_q = math.exp(math.pi * tan_star) * math.tan(math.pi / 4.0 + phi_star / 2.0) ** 2
    n_c = (n_q - 1.0) / tan_star
    n_gamma = 2.0 * (n_q - 1.0) * tan_star
    rho_g = soil.density * gravity
    return (SHAPE_C * (2.0 / 3.0) * soil.cohesion * n_c,
            SHAPE_GAMMA * rho_g * pad_diameter * n_gamma / 2.0,
            SHAPE_Q * rho_g * n_q)


def relative_density(depth: float, p: SoilContactParams) -> float:
    """D_r at ``depth`` [m]: linear from the surface value to the reference depth (Annex A3)."""
    if depth <= 0.0:
        return p.dr_surface
    if depth >= p.reference_depth:
        return p.dr_deep
    return p.dr_surface + p.dr_slope * depth


def strength_coefficient(dr: float, tan_phi: float) -> float:
    """C_ms = 29 (3 + 9.25 D_r) tan(Phi)^(1 + 2.5 D_r) [1] (Annex A3, Bendix 1968)."""
    return 29.0 * (3.0 + 9.25 * dr) * tan_phi ** (1.0 + 2.5 * dr)


def drag_coefficient(dr: float, tan_phi: float, n_g: float) -> float:
    """C_D [1] (Annex A3, Bendix 1968): 0.8 + (4 + 80 D_r) n_g tan Phi for D_r < 0.5,
    0.8 + 4 n_g tan Phi exp(4.83 D_r) otherwise."""
    if dr < 0.5:
        return 0.8 + (4.0 + 80.0 * dr) * n_g * tan_phi
    return 0.8 + 4.0 * n_g * tan_phi * math.exp(4.83 * dr)


def strength_rate(depth: float, p: SoilContactParams) -> float:
    """k_ms = C_ms rho g A_pad [N/m] at ``depth`` [m] (eq. 3.6)."""
    return strength_coefficient(relative_density(depth, p), p.tan_phi) * p.rho_g_area


def drag_factor(depth: float, p: SoilContactParams) -> float:
    """b_dd = C_D rho A_pad [N s2 m-2] at ``depth`` [m] (eq. 3.5)."""
    return drag_coefficient(relative_density(depth, p), p.tan_phi, p.n_g) * p.rho_area


def bearing_capacity(depth: float, p: SoilContactParams) -> float:
    """Ultimate static bearing capacity F_bc = A_pad (C_Nc + C_Ngamma + C_Nq s_n) [N] (eq. 3.7)."""
    return p.bc_constant + p.bc_slope * (depth if depth > 0.0 else 0.0)


def drag_force(depth: float, depth_rate: float, p: SoilContactParams) -> float:
    """F_dd = b_dd v_n^2 [N] for a penetrating pad (v_n > 0), else 0 (eq. 3.5)."""
    if depth_rate <= 0.0:
        return 0.0
    return drag_factor(depth, p) * depth_rate * depth_rate


def bendix_soil_force(depth: float, depth_rate: float, state: SoilState,
                      p: SoilContactParams) -> tuple[float, SoilState]:
    """Normal force of a footpad on granular soil, F_n = F_ms + F_dd (eq. 3.4-3.7, Table 3-4).

    Parameters: depth s_n [m], depth_rate v_n [m/s], ``state`` (:class:`SoilState`),
    ``p`` (:class:`SoilContactParams`). Returns (F_n [N] >= 0, new state); see module docstring.
    """
    s_prev, f, surface, branch = state
    ds = depth - s_prev
    if branch == 4:  # full-elastic after the bearing capacity was exceeded
        f = p.k_s * (depth - surface)
        if f <= 0.0:
            return 0.0, SoilState(depth, 0.0, surface, 4)
        fn = f + p.damping * depth_rate
        return (fn if fn > 0.0 else 0.0), SoilState(depth, f, surface, 4)
    if ds > 0.0:
        if depth <= surface:  # still above the (deformed) surface
            return 0.0, SoilState(depth, 0.0, surface, 3)
        start = s_prev if f > 0.0 or s_prev > surface else surface
        k_ms = strength_rate(0.5 * (start + depth), p)
        f += k_ms * (depth - start)
        return f + drag_force(depth, depth_rate, p), SoilState(depth, f, surface, 1)
    if ds < 0.0 and f > 0.0:
        if branch == 1 and f > bearing_capacity(s_prev, p):
            surface = s_prev - f / p.k_s  # branch 4: elastic about the zero-force depth
            f = p.k_s * (depth - surface)
            if f <= 0.0:
                return 0.0, SoilState(depth, 0.0, surface, 4)
            fn = f + p.damping * depth_rate
            return (fn if fn > 0.0 else 0.0), SoilState(depth, f, surface, 4)
        f_new = f + p.k_s * ds  # branch 2: elastic rebound
        if f_new > 0.0:
            fn = f_new + p.damping * depth_rate
            return (fn if fn > 0.0 else 0.0), SoilState(depth, f_new, surface, 2)
        return 0.0, SoilState(depth, 0.0, s_prev - f / p.k_s, 3)  # separated: store plastic set
    if f > 0.0:  # ds == 0: unchanged; drag if still moving
        return f + (drag_force(depth, depth_rate, p) if branch == 1 else 0.0), SoilState(depth, f, surface, branch)
    return 0.0, SoilState(depth, 0.0, surface, 3)
