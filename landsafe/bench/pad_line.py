"""What holds the COM off the leading-pad line in drop test 2 (issue 21 item 3).

``python -m landsafe.bench validation --pad-line``: drop test 2 with the kerb where the leading
pads land, per candidate mechanism and engine: the horizontal distance d(t) of the system COM
from the line through the leading pads 1 and 2 (positive on the uphill, stable side), the tilt
and the leading legs' primary strokes, against the thesis's timeline (5.2.3: trailing pads at
0.00 s, leading pads into the obstacle at 0.14 s, about -20 deg/s kept until the boundary at
0.66 s). The figure goes to docs/figures/drop_test_2_pad_line.png.
"""

from __future__ import annotations

import math

import numpy as np

from landsafe.touchdown.config import TouchdownConfig, ValidationConfig
from landsafe.touchdown.validation.drop_tests import run_drop_test

THESIS_TIMES = {"trailing pads": 0.0, "leading pads into the obstacle": 0.14, "stability boundary": 0.66}
"""s: the events of test 2 (5.2.3, Fig. 5-6)."""

CASES = (
    ("defaults", {}, {}, {}),
    ("secondary struts 10x stronger (no leg folding: rod yields x 10)", {"rod_yield": 10.0}, {}, {}),
    ("secondary struts yield at half force (folding 2x easier)", {"rod_yield": 0.5}, {}, {}),
    ("bending rods 10x stiffer elastically (k_ss x 10)", {"rod_stiffness": 10.0}, {}, {}),
    ("pad radius 0.10 m (pad line 5 cm nearer the face)", {"pad_radius": 0.10}, {}, {}),
    ("face 0.2 m tall (the pad meets it higher up)", {}, {"obstacle_height": 0.2}, {}),
    ("face 2 cm downhill of the landing point", {}, {"obstacle_offset": 0.02}, {}),
)
"""(label, spec changes, ValidationConfig keys, TouchdownConfig keys) of the candidates, one at a time."""


def _spec_variant(spec, rod_yield: float = 1.0, rod_stiffness: float = 1.0, pad_radius: float | None = None):
    data = spec.model_dump()
    for key in ("tension_a", "tension_c", "compression_a"):
        data["secondary_absorber"][key] *= rod_yield
    data["secondary_absorber"]["stiffness"] *= rod_stiffness
    if pad_radius is not None:
        data["leg"]["footpad"]["radius"] = pad_radius
    return type(spec).model_validate(data)


def pad_line_distance(ds) -> np.ndarray:
    """Horizontal distance [m] of the COM from the line through pads 1 and 2, per record row,
    positive on the side of pads 3 and 4 (uphill in tests 1 and 2)."""
    p1 = ds.pad_position.sel(leg=1).values[:, :2]
    p2 = ds.pad_position.sel(leg=2).values[:, :2]
    com = ds.com.values[:, :2]
    trail = ds.pad_position.sel(leg=[3, 4]).mean("leg").values[:, :2]
    u = p2 - p1
    u /= np.linalg.norm(u, axis=1, keepdims=True)

    def side(p):
        rel = p - p1
        return rel[:, 0] * u[:, 1] - rel[:, 1] * u[:, 0]

    return side(com) * np.sign(side(trail))


def pad_line_rows(spec, engines=("compiled", "drake"), cases=CASES, t_max_drake: float = 0.8) -> list[dict]:
    """Per case and engine: outcome, min d_stab, d at the leading impact and its minimum over
    0.15-0.66 s, max tilt, peak s_p1 / s_p2, the time series for the figure."""
    rows = []
    for label, spec_keys, cfg_keys, settings_keys in cases:
        variant = _spec_variant(spec, **spec_keys)
        for engine in engines:
            cfg = ValidationConfig(**cfg_keys, t_max=1.5 if engine == "compiled" else t_max_drake)
            res = run_drop_test(variant, 2, cfg, TouchdownConfig(engine=engine, **settings_keys))
            row = {"case": label, "engine": engine, "status": res.status,
                   "min_d_stab": res.measures["stability_distance"]}
            if res.status != "failed":
                ds = res.timeseries
                t = ds.time.values
                d = pad_line_distance(ds)
                window = (t > 0.15) & (t < 0.66)
                lead = int(np.argmax(ds.pad_normal_force.sel(leg=1).values > 0.0))
                row.update(t=t, d=d, tilt=np.degrees(ds.tilt.values), s_p1=ds.primary_stroke.sel(leg=1).values,
                           s_p2=ds.primary_stroke.sel(leg=2).values, t_lead=float(t[lead]), d_lead=float(d[lead]),
                           d_min=float(d[window].min()) if window.any() else math.nan,
                           max_tilt=float(np.degrees(ds.tilt.values).max()),
                           s_p1_max=1e3 * float(ds.primary_stroke.sel(leg=1).max()))
            rows.append(row)
    return rows


def pad_line_figure(rows: list[dict], path) -> None:
    """d(t), tilt(t) and the leading strokes of the 'defaults' case on each engine, with the
    thesis's events (small PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(6.0, 6.0), sharex=True, dpi=80)
    for row in rows:
        if row["case"] != "defaults" or "t" not in row:
            continue
        style = "-" if row["engine"] == "compiled" else "--"
        axes[0].plot(row["t"], row["d"], style, label=f"{row['engine']}")
        axes[1].plot(row["t"], row["tilt"], style, label=row["engine"])
        axes[2].plot(row["t"], 1e3 * row["s_p1"], style, label=f"s_p1 {row['engine']}")
        axes[2].plot(row["t"], 1e3 * row["s_p2"], style, alpha=0.6, label=f"s_p2 {row['engine']}")
    for ax in axes:
        for name, t in THESIS_TIMES.items():
            ax.axvline(t, color="0.6", lw=0.8)
    axes[0].axhspan(0.1, 0.2, color="0.9")  # the estimate of issue 21 for a tip at 0.66 s
    axes[0].set_ylabel("COM to leading-pad line [m]")
    axes[1].set_ylabel("tilt [deg]")
    axes[2].set_ylabel("primary stroke [mm]")
    axes[2].set_xlabel("time [s] (grey lines: 5.2.3's 0.00 / 0.14 / 0.66 s)")
    for ax in axes:
        ax.legend(fontsize=7)
    axes[0].set_title("Drop test 2 with the kerb at the landing point")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
