"""The four LEM-4C drop tests of Table 4-2 (thesis 4.3) and the outcomes reported in 5.2.2-5.2.5.

All tests: Earth gravity (LAMA facility, 4.2), v_z = -3.0 m/s, v_x = -1.0 m/s towards the
downhill direction, level platform. Tests 1-2: 2-2 orientation (Phi = -45 deg: legs 1, 2
leading), slope 15 / 20 deg; test 3: 1-2-1 (Phi = 0: leg 1 leading), slope 20 deg; tests 1-3
with the concrete obstacle blocking the leading pads; test 4: flat oiled steel plate, 1-2-1.

Readings (docs/touchdown.md): world +x is the downhill direction and the direction of the
horizontal velocity; ramp friction ``mu_ramp``, oiled steel ``mu_oiled_steel`` (the thesis
gives neither). The obstacle (SPEC-INDEX "The drop-test obstacle"): the leading pads "touch
down into the obstacle" at the leading impact (5.2.2-5.2.4), so its face, perpendicular to the
ramp and ``obstacle_height`` tall, a block ``obstacle_depth`` deep, stands where the leading pads
land: :func:`leading_landing` finds that point by a first pass of the compiled engine on the bare
ramp (the trailing impact turns the lander before the leading pads land, so the release
positions do not give it), and the face is put at the leading pads' rims there (the farthest
downhill they sway while lower than the face, so that they come down beside it, not onto its
top) plus ``obstacle_offset``. Both engines get that one placement.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from landsafe.lander.spec import LanderSpec
from landsafe.numerics import product
from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.engines import simulate_touchdown
from landsafe.touchdown.kernel import STEP_OK
from landsafe.touchdown.plant import _spec_key, build_model
from landsafe.touchdown.simulate import TouchdownConditions, TouchdownResult, _Run, _resolve_gravity, attitude_matrix
from landsafe.touchdown.slots import LO_F_N, LO_PAD, OUT_LEG, OUT_PER_LEG
from landsafe.touchdown.terrain import Obstacle, Terrain

_LANDING_T_MAX = 0.5  # s: the leading pads land within 0.1-0.15 s in tests 1-3 (5.2.2-5.2.4)
_TOP_MARGIN = 0.01    # m: a sole this far above the kerb's top still meets it within a step (contact
#                       prediction gap + dt * rate, and the kernel's vertical sole offset d_sole (1 - cos S))
_LANDINGS: dict[tuple, tuple] = {}


@dataclass(frozen=True)
class DropTest:
    """One row of Table 4-2 and what 5.2.2-5.2.5 report for it (thesis values, SI)."""

    number: int
    objective: str
    roll_deg: float
    slope_deg: float
    obstacle: bool
    outcome: str                         # "stable" | "unstable"
    leading: tuple[int, ...]             # legs (1-based) the obstacle blocks: ``leading_pads`` at release
    reported: tuple[tuple[str, float, str, str], ...]  # (quantity, value, unit, thesis source)


DROP_TESTS: dict[int, DropTest] = {
    1: DropTest(1, "stability (marginal stable)", -45.0, 15.0, True, "stable", (1, 2), (
        ("max_tilt", 21.2, "deg", "5.2.2 t = 0.38 s: effective tilt into the downhill direction"),
        ("time_to_rest", 0.68, "s", "5.2.2 t = 0.68 s: final rest position"),
        ("s_p1", 95.0, "mm", "5.2.2 t = 0.11 s"), ("F_p1", 6.3, "kN", "5.2.2 t = 0.11 s"),
        ("s_p4", 40.0, "mm", "5.2.2 t = 0.00 s"), ("F_p4", 6.2, "kN", "5.2.2 t = 0.00 s"),
        ("face_load_delay", 0.0, "ms", "5.2.2 t = 0.11 s: footpads 1 and 2 touch down into the obstacle"))),
    2: DropTest(2, "stability (marginal unstable)", -45.0, 20.0, True, "unstable", (1, 2), (
        ("s_p1", 107.0, "mm", "5.2.3 t = 0.14 s"), ("F_p1", 6.7, "kN", "5.2.3 t = 0.14 s"),
        ("s_p4", 35.0, "mm", "5.2.3 t = 0.00 s"), ("F_p4", 6.0, "kN", "5.2.3 t = 0.00 s"),
        ("time_unstable", 0.66, "s", "5.2.3 t = 0.66 s: crosses its stability boundary"),
        ("face_load_delay", 0.0, "ms", "5.2.3 t = 0.14 s: impact of the footpads 1 and 2 into the obstacle"))),
    3: DropTest(3, "max. primary and secondary strut compression", 0.0, 20.0, True, "stable", (1,), (
        ("s_p1", 140.0, "mm", "5.2.4 t = 0.16 s"), ("F_p1", 7.8, "kN", "5.2.4 t = 0.16 s"),
        ("s_s11_compression", 80.0, "mm", "5.2.4 measured (thesis: likely test-set-up outlier)"),
        ("s_s12_compression", 44.0, "mm", "5.2.4 measured; simulation ~ equal on both struts"),
        ("F_s11", 2.9, "kN", "5.2.4"), ("F_s12", 2.7, "kN", "5.2.4"),
        ("max_tilt", 26.0, "deg", "5.2.4 t = 0.51 s: maximum yaw angle |Psi|"),
        ("face_load_delay", 0.0, "ms", "5.2.4 t = 0.16 s: footpad 1 touches down into the obstacle"))),
    4: DropTest(4, "max. secondary strut tension", 0.0, 0.0, False, "stable", (), (
        ("s_s11_tension", 14.0, "mm", "5.2.5 t = 0.00 s"), ("s_s12_tension", 10.0, "mm", "5.2.5 t = 0.00 s"),
        ("F_s11", 2.6, "kN", "5.2.5 (tension)"), ("F_s12", 2.3, "kN", "5.2.5 (tension)"),
        ("s_p1", 84.0, "mm", "5.2.5 t = 0.00 s"), ("F_p1", 6.9, "kN", "5.2.5"),
        ("rebound", 1.0, "1", "5.2.5 t = 0.14 s: the platform bounces off (1 = yes)"))),
}


def leading_pads(spec: LanderSpec, roll: float, downhill: np.ndarray) -> np.ndarray:
    """Indices of the leading pads: those within a pad radius of the farthest-downhill pad at
    release (2-2: legs 1 and 2; 1-2-1: leg 1), for attitude ``roll`` [rad] and the unit
    ``downhill`` vector of the ramp."""
    model = build_model(spec)
    along = product(model.foot_nominal, attitude_matrix(roll, 0.0, 0.0).T) @ downhill
    return np.flatnonzero(along > along.max() - spec.leg.footpad.radius)


def leading_landing(spec: LanderSpec, test: DropTest, cfg: ValidationConfig,
                    settings: TouchdownConfig | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The leading pads' descent onto the bare ramp of drop test ``test``, by the compiled engine
    (``settings`` with ``engine`` ignored).

    Returns
    -------
    lead : (k,) int
        Indices of the leading pads (``leading_pads``).
    t_land : (k,) float
        First ramp contact of each [s].
    reach : (k,) float
        Farthest downhill along-ramp coordinate p . d [m] that each pad joint reaches while its
        sole is lower than the kerb's top (``cfg.obstacle_height`` + 1 cm) above the ramp, up to
        its landing: the legs
        ring after the trailing impact, so a pad sways 1.5-3 cm along the ramp in its last 0.2 m
        of descent, and a face uphill of that point would take the pad onto the kerb's top.

    Raises RuntimeError if a leading pad has not touched the ramp by 0.5 s.
    """
    settings = (settings or TouchdownConfig()).model_copy(update={"engine": "compiled"})
    roll = math.radians(test.roll_deg)
    key = (_spec_key(spec), test.number, cfg.mu_ramp, cfg.gravity, cfg.obstacle_height,
           tuple(sorted(settings.model_dump().items())))
    if key not in _LANDINGS:
        terrain = Terrain(slope=math.radians(test.slope_deg))
        cond = TouchdownConditions(v_vertical=3.0, v_horizontal=1.0, azimuth=0.0, roll=roll)
        lead = leading_pads(spec, roll, terrain.downhill)
        run = _Run(build_model(spec), terrain, cond, None, _resolve_gravity(cfg.gravity)[1], settings, cfg.mu_ramp)
        times = np.full(lead.size, np.nan)
        land = np.zeros(lead.size)
        reach = np.full(lead.size, -np.inf)
        sole = spec.leg.footpad.thickness
        code = STEP_OK
        for step in range(1, int(round(_LANDING_T_MAX / settings.dt)) + 1):
            code, _ = run.advance(1)
            legs = run.out[OUT_LEG:].reshape(-1, OUT_PER_LEG)
            pads = legs[lead, LO_PAD:LO_PAD + 3]
            height = pads @ terrain.plane_normal - sole
            band = np.isnan(times) & (height > 0.5 * cfg.obstacle_height) & (height < cfg.obstacle_height + _TOP_MARGIN)
            reach[band] = np.maximum(reach[band], pads[band] @ terrain.downhill)
            new = np.isnan(times) & (legs[lead, LO_F_N] > 0.0)
            times[new] = step * settings.dt
            land[new] = pads[new] @ terrain.downhill
            if not np.isnan(times).any() or code != STEP_OK:
                break
        if np.isnan(times).any():
            raise RuntimeError(f"drop test {test.number}: leading pads {lead + 1} not on the ramp by "
                               f"{_LANDING_T_MAX} s (step code {code})")
        if len(_LANDINGS) > 256:  # a calibration sweep visits many (spec, settings); keep memory bounded
            _LANDINGS.clear()
        _LANDINGS[key] = (lead, times, land, reach)
    return _LANDINGS[key]


def drop_test_setup(spec: LanderSpec, test: DropTest, cfg: ValidationConfig,
                    settings: TouchdownConfig | None = None):
    """(terrain, conditions, mu) of ``test`` for ``spec``; see the module docstring.

    The face's foot lies ``obstacle_offset`` downhill (along the ramp) of the farthest leading
    pad rim at its landing or on its way down past the kerb's top (``leading_landing``):
    along-ramp coordinate s_f = max(land, reach) + r_pad + offset, horizontal distance s_f cos S
    (S the slope)."""
    roll = math.radians(test.roll_deg)
    cond = TouchdownConditions(v_vertical=3.0, v_horizontal=1.0, azimuth=0.0, roll=roll)
    slope = math.radians(test.slope_deg)
    obstacle = None
    if test.obstacle:
        _, _, land, reach = leading_landing(spec, test, cfg, settings)
        s_face = float(max(land.max(), reach.max())) + spec.leg.footpad.radius + cfg.obstacle_offset
        obstacle = Obstacle(distance=s_face * math.cos(slope), height=cfg.obstacle_height, depth=cfg.obstacle_depth)
    terrain = Terrain(slope=slope, obstacle=obstacle)
    mu = cfg.mu_ramp if test.obstacle else cfg.mu_oiled_steel
    return terrain, cond, mu


def run_drop_test(spec: LanderSpec, number: int, cfg: ValidationConfig | None = None,
                  settings: TouchdownConfig | None = None) -> TouchdownResult:
    """Simulate drop test ``number`` (1-4) with time series recorded."""
    cfg = cfg or ValidationConfig()
    if number not in DROP_TESTS:
        raise ValueError(f"drop test must be one of {sorted(DROP_TESTS)}, got {number!r}")
    base = settings or TouchdownConfig()
    settings = base.model_copy(update={"t_max": cfg.t_max, "record_every": 1})
    terrain, cond, mu = drop_test_setup(spec, DROP_TESTS[number], cfg, settings)
    return simulate_touchdown(spec, terrain, cond, soil="R", gravity=cfg.gravity, settings=settings,
                              record=True, mu=mu)


FACE_LOAD = 1.0e3
"""N: a face force at least this carries the pad (about a sixth of the 6.3 kN leading-leg force of
5.2.2). Both engines' catches in tests 2 and 3 reach 5-11 kN within 1 ms of their onset; the
touches of test 1's landing stay below 0.2 kN (docs/touchdown.md, "Test 1's leading pads")."""


def first_contacts(result: TouchdownResult, leg: int, load: float = 0.0) -> tuple[int | None, int | None]:
    """Record rows of pad ``leg``'s (1-based) first ground contact and of the first time the
    obstacle face pushes on it with more than ``load`` [N]; None where that never happens."""
    ds = result.timeseries
    ground = ds.pad_normal_force.sel(leg=leg).values > 0.0
    face = ds.obstacle_force.sel(leg=leg).values > load
    return (int(ground.argmax()) if ground.any() else None, int(face.argmax()) if face.any() else None)


def face_delay(result: TouchdownResult, leading: tuple[int, ...], load: float = 0.0) -> float:
    """Largest |t_face - t_ground| [s] over the ``leading`` legs (1-based), between a pad's first
    ground contact and the first time the obstacle face pushes on it with more than ``load`` [N]
    (0: any touch; ``FACE_LOAD``: a load-bearing contact); inf if one never gets there."""
    t = result.timeseries.time.values
    worst = -math.inf
    for leg in leading:
        i_ground, i_face = first_contacts(result, leg, load)
        if i_ground is None or i_face is None:
            return math.inf
        worst = max(worst, abs(float(t[i_face] - t[i_ground])))
    return worst


def _ours(result: TouchdownResult, quantity: str, leading: tuple[int, ...] = ()) -> float:
    """Our value of a reported quantity (``DropTest.reported``, its unit); ``leading``: the legs the
    obstacle blocks, for ``face_load_delay`` (the delay from the leading pads' landing to the face
    carrying them, ``face_delay`` with ``FACE_LOAD``)."""
    ds = result.timeseries
    m = result.measures
    if quantity == "max_tilt":
        return math.degrees(m["max_tilt"])
    if quantity == "time_to_rest":
        return m["time_to_rest"]
    if quantity == "time_unstable":
        return float(ds.time.values[-1]) if result.status == "unstable" else math.nan
    if quantity == "face_load_delay":
        return 1e3 * face_delay(result, leading, FACE_LOAD)
    if quantity == "rebound":
        n_contact = (ds.pad_normal_force > 0.0).sum("leg").values
        first = int(np.argmax(n_contact > 0))
        airborne = n_contact[first:] == 0
        touched_again = np.any(n_contact[first:][np.argmax(airborne):] > 0) if airborne.any() else False
        return 1.0 if airborne.any() and touched_again else 0.0
    if quantity.startswith("s_p"):
        return 1e3 * float(ds.primary_stroke.sel(leg=int(quantity[3])).max())
    if quantity.startswith("F_p"):
        return 1e-3 * float(ds.primary_force.sel(leg=int(quantity[3])).max())
    if quantity.startswith("s_s"):
        ext = ds.secondary_extension.sel(leg=int(quantity[3]), strut=int(quantity[4]))
        return 1e3 * float(ext.max() if quantity.endswith("tension") else -ext.min())
    if quantity.startswith("F_s"):
        f = ds.secondary_force.sel(leg=int(quantity[3]), strut=int(quantity[4]))
        return 1e-3 * float(np.abs(f).max())
    raise ValueError(f"unknown drop-test quantity {quantity!r}")


def drop_test_rows(number: int, result: TouchdownResult) -> list[dict]:
    """Comparison rows (ours vs the thesis) of one drop test for ``drop_tests.csv``."""
    test = DROP_TESTS[number]
    rows = [{"test": number, "quantity": "outcome", "thesis": test.outcome, "ours": result.status, "unit": "1",
             "source": "Table 4-2 / 5.2", "note": result.reason}]
    for quantity, value, unit, source in test.reported:
        ours = _ours(result, quantity, test.leading) if result.status != "failed" else math.nan
        rows.append({"test": number, "quantity": quantity, "thesis": value, "ours": round(ours, 4),
                     "unit": unit, "source": source, "note": ""})
    return rows
