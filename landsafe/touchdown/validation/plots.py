"""Drop-test plots in the manner of Figs. 5-4 / 5-5: attitude and rates, strut forces and strokes."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def plot_drop_test(ds, number: int, path: str | Path, title: str | None = None) -> None:
    """Four panels: attitude, body rates, primary strut force/stroke of legs 1 and 4 (or 3), secondary strokes.

    ``title`` replaces the drop-test title (``landsafe.touchdown.replay`` plots campaign samples)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = ds.time.values
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for name, label in (("pitch", "Theta"), ("yaw", "Psi"), ("tilt", "tilt")):
        ax[0, 0].plot(t, np.degrees(ds[name].values), label=label)
    ax[0, 0].set_ylabel("attitude [deg]")
    for name, label in (("rate_q", "q"), ("rate_r", "r")):
        ax[0, 1].plot(t, np.degrees(ds[name].values), label=label)
    ax[0, 1].set_ylabel("body rate [deg/s]")
    legs = [1, int(ds.leg.values[-1])]
    for leg in legs:
        ax[1, 0].plot(t, -1e-3 * ds.primary_force.sel(leg=leg).values, label=f"F_p{leg} [kN]")
        ax[1, 0].plot(t, -1e3 * ds.primary_stroke.sel(leg=leg).values / 10.0, "--", label=f"s_p{leg} [cm]")
    ax[1, 0].set_ylabel("primary strut (compression < 0)")
    for strut in (1, 2):
        ax[1, 1].plot(t, -1e3 * ds.secondary_extension.sel(leg=1, strut=strut).values, label=f"s_s1{strut} [mm]")
    ax[1, 1].set_ylabel("secondary stroke (compression > 0)")
    for a in ax.ravel():
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    for a in ax[1]:
        a.set_xlabel("time [s]")
    fig.suptitle(title or f"LEM-4C drop test {number}: {ds.attrs.get('status', '')}")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
