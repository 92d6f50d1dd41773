"""Whether the drop-test kerb catches the leading pads at their landing (issue 21 item 1).

``python -m landsafe.bench validation --kerb``: drop tests 1-3 at the defaults on both engines, per
leading pad: its first ramp contact, the first touch of the face and the first time the face
carries it (more than ``FACE_LOAD``), the largest face force within 20 ms of the landing, the
pad joint's speed along the ramp just before it lands (+ downhill) and how much of its primary
crush is done when the face first carries it. Then the figure
docs/figures/drop_test_1_leading_pads.png: test 1's leading pad on a ramp with the face out of
reach, its along-ramp position against its sole height, both engines, with the face where the
placement puts it (docs/touchdown.md, "Test 1's leading pads").
"""

from __future__ import annotations

import math

import numpy as np

from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.terrain import Terrain
from landsafe.touchdown.validation.drop_tests import DROP_TESTS, FACE_LOAD, drop_test_setup, first_contacts, run_drop_test

_WINDOW = 0.020      # s: the criterion's window after the landing (issue 21 item 1)
_APPROACH = 0.002    # s: the pad's along-ramp speed is taken over this time before its landing
_CLEAR = 0.5         # m: face offset that keeps the kerb out of the pads' reach for the trajectory figure


def leading_contacts(result, number: int) -> list[dict]:
    """Per leading pad of drop test ``number`` (``DropTest.leading``) in ``result`` (recorded every
    step): times [s] of its first ramp contact, first face touch and first face load above
    ``FACE_LOAD`` (nan if none), the largest face force [N] within 20 ms of the landing, its
    along-ramp speed [m s-1] over the 2 ms before it lands (+ downhill) and its primary stroke
    at the first face load as a fraction of the stroke's peak."""
    test = DROP_TESTS[number]
    ds = result.timeseries
    t = ds.time.values
    downhill = Terrain(slope=math.radians(test.slope_deg)).downhill
    rows = []
    k = max(1, int(round(_APPROACH / (t[1] - t[0]))))
    for leg in test.leading:
        i0, i_touch = first_contacts(result, leg)
        _, i_load = first_contacts(result, leg, FACE_LOAD)
        face = ds.obstacle_force.sel(leg=leg).values
        along = ds.pad_position.sel(leg=leg).values @ downhill
        stroke = ds.primary_stroke.sel(leg=leg).values
        window = (t >= t[i0]) & (t <= t[i0] + _WINDOW)
        rows.append({
            "test": number, "leg": leg, "t_ground": float(t[i0]),
            "t_touch": float(t[i_touch]) if i_touch is not None else math.nan,
            "t_load": float(t[i_load]) if i_load is not None else math.nan,
            "max_face_force": float(face[window].max()),
            "speed": float((along[i0] - along[i0 - k]) / (t[i0] - t[i0 - k])),
            "crushed": float(stroke[i_load] / stroke.max()) if i_load is not None else math.nan,
        })
    return rows


def kerb_rows(spec, engines=("compiled", "drake"), t_max_drake: float = 0.25) -> list[dict]:
    """``leading_contacts`` of drop tests 1-3 at the defaults on each engine (the Drake runs stop
    at ``t_max_drake`` [s], past the leading crush)."""
    rows = []
    for engine in engines:
        cfg = ValidationConfig(t_max=1.5 if engine == "compiled" else t_max_drake)
        for number in (1, 2, 3):
            result = run_drop_test(spec, number, cfg, TouchdownConfig(engine=engine))
            rows += [{"engine": engine, **r} for r in leading_contacts(result, number)]
    return rows


def approach_tracks(spec, engines=("compiled", "drake")) -> dict:
    """Drop test 1's leading pad 1 with the kerb moved out of reach: engine -> (along-ramp position
    relative to its landing point [m], sole height above the ramp [m]) over its last 0.1 m of
    descent and 30 ms on the ramp, and the face's position relative to that landing point at the
    default placement [m]."""
    test = DROP_TESTS[1]
    tracks = {}
    for engine in engines:
        settings = TouchdownConfig(engine=engine, t_max=0.2)
        terrain, _, _ = drop_test_setup(spec, test, ValidationConfig(), settings)
        s_face = terrain.obstacle.distance / math.cos(terrain.slope)
        result = run_drop_test(spec, 1, ValidationConfig(obstacle_offset=_CLEAR, t_max=0.2), settings)
        ds = result.timeseries
        p = ds.pad_position.sel(leg=1).values
        along = p @ terrain.downhill
        sole = p @ terrain.plane_normal - spec.leg.footpad.thickness
        i0, _ = first_contacts(result, 1)
        t = ds.time.values
        keep = (sole < 0.1) & (t < t[i0] + 0.03)
        tracks[engine] = (along[keep] - along[i0], sole[keep], s_face - spec.leg.footpad.radius - along[i0])
    return tracks


def approach_figure(tracks: dict, face_height: float, path) -> None:
    """Test 1's leading pad approaching the ramp (``approach_tracks``), both engines: along-ramp
    position [mm] against sole height [mm], with the face (joint-equivalent, default placement)
    and the kerb's top."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for (engine, (along, sole, face)), colour in zip(tracks.items(), ("C0", "C1")):
        ax.plot(1e3 * along, 1e3 * sole, color=colour, label=f"{engine}: pad 1 joint")
        ax.plot([1e3 * face, 1e3 * face], [0.0, 1e3 * face_height], color=colour, ls="--",
                label=f"{engine}: face (joint-equivalent), default placement")
    ax.axhline(1e3 * face_height, color="0.5", lw=0.8, ls=":", label="kerb top")
    ax.set_xlabel("along the ramp from the landing point [mm] (+ downhill)")
    ax.set_ylabel("sole above the ramp [mm]")
    ax.set_title("Drop test 1: the leading pad comes down moving uphill")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
