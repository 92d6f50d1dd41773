"""An upper bound on slope tip-over: a planar rigid lander whose pad impacts stick and absorb
all the approach velocity (the most tip-prone idealisation of a touchdown; cross-check of
thesis 6.3.2 / Table 6-3, docs/touchdown.md "Open").

The lander is cut in the plane through the downhill direction: a rigid body (mass m, pitch
inertia I about the COM) with two pads at (+-a, -h) from the COM, a the horizontal distance of
the COM from the tipping line (a = r_FP cos(pi/n) for a leg pair leading, "2-2"; a = r_FP for one
leg leading, "1-2-1"; h = h_COM). It arrives level at sink speed v_v and downhill speed v_h on a
plane of slope S, so the uphill pad touches first. Each pad impact is perfectly plastic with the
pad sticking (the pad's velocity becomes zero): no energy returns from crushed legs and nothing
slides, both of which help stability in the full model. Between the impacts the uphill pad either
leaves the ground after its impact (``pivot=False``: free flight, what a lunar touchdown does) or
stays pinned (``pivot=True``: the lander swings about it). After the downhill-pad impact the
lander rotates about that pad with the angular momentum it brought; it tips over if that
rotation's kinetic energy lifts the COM over the pad (thesis 3.4.1: "dynamically stable when the
rotational kinetic energy is insufficient to lift the COM through the stability plane").

``python -m landsafe.touchdown.validation.tipping_bound [lander.yaml]`` prints, per slope, the
smallest downhill speed that tips the LEM-4C and the probability of a touchdown that fast under
the Table 6-1 GNC dispersions (a 2-2 orientation everywhere, which over-counts: 1-2-1 needs far
more).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import integrate, optimize


@dataclass(frozen=True)
class PlanarLander:
    """Rigid planar lander: mass [kg], pitch inertia about the COM [kg m2], COM height above the
    pad soles h [m], horizontal COM-to-tipping-line distance a [m]."""

    mass: float
    inertia: float
    height: float
    half_base: float

    @classmethod
    def from_spec(cls, spec, mode: str = "2-2") -> "PlanarLander":
        """From a ``LanderSpec`` (``landsafe.lander.mass_properties``) for a "2-2" or "1-2-1" approach."""
        from landsafe.lander import mass_properties

        mp = mass_properties(spec)
        r_fp = mp.footprint_diameter / 2.0
        n = spec.n_legs
        if mode not in ("2-2", "1-2-1"):
            raise ValueError(f"mode must be '2-2' or '1-2-1', got {mode!r}")
        a = r_fp * math.cos(math.pi / n) if mode == "2-2" else r_fp
        pitch = float(max(mp.inertia[1, 1], mp.inertia[2, 2]))  # about a horizontal axis (body x is up)
        return cls(mp.mass, pitch, mp.com_height, a)


def _cross(r, v) -> float:
    return float(r[0] * v[1] - r[1] * v[0])


def _rot(phi: float) -> np.ndarray:
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s], [s, c]])


def tips_over(lander: PlanarLander, slope: float, v_vertical: float, v_downhill: float, gravity: float,
              pivot: bool = False) -> bool:
    """Whether the idealised touchdown tips over (SI: slope in rad, speeds in m/s, gravity in m/s2).

    World frame: x horizontal downhill, z up; the plane is z = -x tan(slope). Angles are
    counter-clockwise, so tipping downhill is a negative rotation.
    """
    m, inertia, h, a = lander.mass, lander.inertia, lander.height, lander.half_base
    tan_s, cos_s = math.tan(slope), math.cos(slope)

    def pad(p, phi, side):  # side +1: downhill pad, -1: uphill pad
        return p + _rot(phi) @ np.array([side * a, -h])

    def gap(q) -> float:  # normal distance of a point above the plane
        return float((q[1] + tan_s * q[0]) * cos_s)

    # place the level lander with its uphill pad on the plane
    p = np.array([0.0, 0.0])
    p[1] -= gap(pad(p, 0.0, -1)) / cos_s
    phi, v, omega = 0.0, np.array([v_downhill, -v_vertical]), 0.0
    if slope <= 0.0:  # both pads land at once: only the downhill-pad impact can start a tip-over
        return _tips_about_downhill_pad(m, inertia, gravity, p - pad(p, phi, +1), v, omega)
    # 1. plastic sticking impact of the uphill pad: impulse J with v_pad + dv_pad(J) = 0
    r = pad(p, phi, -1) - p
    k_mat = np.array([[1 / m + r[1] ** 2 / inertia, -r[0] * r[1] / inertia],
                      [-r[0] * r[1] / inertia, 1 / m + r[0] ** 2 / inertia]])
    v_pad = v + omega * np.array([-r[1], r[0]])
    impulse = np.linalg.solve(k_mat, -v_pad)
    v = v + impulse / m
    omega += _cross(r, impulse) / inertia
    # 2. until the downhill pad touches the plane
    if pivot:
        hinge = pad(p, phi, -1)
        arm0 = p - hinge
        i_hinge = inertia + m * float(arm0 @ arm0)
        w0 = (inertia * omega + m * _cross(arm0, v)) / i_hinge

        def rhs(_t, y):
            arm = _rot(y[0] - phi) @ arm0
            return [y[1], -m * gravity * arm[0] / i_hinge]

        def lands(_t, y):
            return gap(hinge + _rot(y[0] - phi) @ (pad(p, phi, +1) - hinge))
        lands.terminal, lands.direction = True, -1
        sol = integrate.solve_ivp(rhs, (0.0, 30.0), [phi, w0], events=lands, rtol=1e-10, atol=1e-12)
        if not sol.t_events[0].size:
            return False  # swings back onto its uphill side
        phi_t, omega = sol.y_events[0][0]
        arm = _rot(phi_t - phi) @ arm0
        p, phi = hinge + arm, phi_t
        v = omega * np.array([-arm[1], arm[0]])
    else:
        def state(t):
            return (p + v * t + np.array([0.0, -0.5 * gravity * t * t]), phi + omega * t)

        def lands(t):
            q, ph = state(t)
            return gap(pad(q, ph, +1))
        t_hi = 0.01
        while lands(t_hi) > 0.0:
            t_hi *= 1.5
            if t_hi > 60.0:
                return False
        t_hit = optimize.brentq(lands, 0.0, t_hi, xtol=1e-12)
        # free flight needs the uphill pad to stay off the plane (else it is the pinned case)
        if min(gap(pad(*state(t), -1)) for t in np.linspace(0.0, t_hit, 200)[1:]) < -1e-6:
            return False
        p, phi = state(t_hit)
        v = v + np.array([0.0, -gravity * t_hit])
    # 3. plastic sticking impact of the downhill pad
    return _tips_about_downhill_pad(m, inertia, gravity, p - pad(p, phi, +1), v, omega)


def _tips_about_downhill_pad(m, inertia, gravity, arm, v, omega) -> bool:
    """Plastic sticking impact of the downhill pad (``arm``: pad -> COM): the angular momentum about
    the pad is conserved; the rotation tips the lander if its energy lifts the COM over the pad."""
    i_pad = inertia + m * float(arm @ arm)
    omega_after = (inertia * omega + m * _cross(arm, v)) / i_pad
    if omega_after >= 0.0:
        return False  # rotates back onto the uphill pad
    barrier = m * gravity * (math.hypot(arm[0], arm[1]) - arm[1])  # lift of the COM over the pad
    return 0.5 * i_pad * omega_after ** 2 >= barrier


def tipping_speed(lander: PlanarLander, slope: float, v_vertical: float, gravity: float,
                  v_max: float = 3.0, tol: float = 1e-3) -> float:
    """Smallest downhill speed [m/s] in [0, v_max] that tips the lander, free flight or pinned
    uphill pad, whichever tips first (inf if none). Bisection; tipping is monotone in v_h here."""
    def tips(vh):
        return (tips_over(lander, slope, v_vertical, vh, gravity, pivot=False)
                or tips_over(lander, slope, v_vertical, vh, gravity, pivot=True))
    if tips(0.0):
        return 0.0
    if not tips(v_max):
        return math.inf
    lo, hi = 0.0, v_max
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if tips(mid) else (mid, hi)
    return hi


def tipping_probability(lander: PlanarLander, slope: float, gravity: float, n: int = 200_000,
                        seed: int = 1) -> float:
    """P(downhill speed >= tipping speed) under the Table 6-1 post-processing dispersions (v_v
    Gaussian mu 2, 3 sigma 1 in [1, 3] m/s; v_h Rayleigh 3 sigma 1 in [0, 1.5] m/s; azimuth
    uniform; the downhill component v_h cos chi), tipping speed interpolated over v_v."""
    from scipy import stats

    rng = np.random.default_rng(seed)
    v_v = stats.truncnorm(-3.0, 3.0, loc=2.0, scale=1.0 / 3.0).rvs(n, random_state=rng)
    v_h = stats.rayleigh(scale=1.0 / 3.0).rvs(n, random_state=rng)
    keep = v_h <= 1.5
    v_v, v_h = v_v[keep], v_h[keep]
    downhill = v_h * np.cos(rng.uniform(-math.pi, math.pi, v_h.size))
    grid = np.linspace(1.0, 3.0, 9)
    need = np.array([tipping_speed(lander, slope, vv, gravity) for vv in grid])
    return float(np.mean(downhill >= np.interp(v_v, grid, need)))


def main(argv: list[str] | None = None) -> int:
    import sys
    from pathlib import Path

    from landsafe.lander import load_lander_spec
    from landsafe.touchdown.soils import GRAVITY

    argv = list(sys.argv[1:] if argv is None else argv)
    path = Path(argv[0]) if argv else Path(__file__).resolve().parents[3] / "config" / "landers" / "lem4c.yaml"
    spec = load_lander_spec(path)
    g = GRAVITY["L"]
    for mode in ("2-2", "1-2-1"):
        lander = PlanarLander.from_spec(spec, mode)
        for slope_deg in (5, 10, 15, 20, 25):
            s = math.radians(slope_deg)
            speed = tipping_speed(lander, s, 2.0, g)
            prob = tipping_probability(lander, s, g) if mode == "2-2" else math.nan
            print(f"{spec.name} {mode:5s} slope {slope_deg:2d} deg: tips at v_h,downhill >= {speed:.2f} m/s "
                  f"(v_v = 2 m/s, lunar g); P(tip) under Table 6-1 = {prob:.4f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
