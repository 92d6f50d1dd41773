"""Figures of the dispersion stage: Fig. 8-12 (cell probabilities), 8-13 (contours over the
site's hillshade) and 8-14 (encounter curves)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from landsafe.dispersion.initial_dispersion import CellGrid
from landsafe.raster import plot_extent


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def mass_levels(p: np.ndarray, fractions=(0.99, 0.9, 0.5)) -> np.ndarray:
    """Cell-probability levels whose super-level sets hold ``fractions`` of the mass (ascending)."""
    v = np.sort(p.ravel())[::-1]
    cum = np.cumsum(v) / v.sum()
    levels = np.array([v[min(np.searchsorted(cum, f), v.size - 1)] for f in fractions])
    return np.unique(levels[levels > 0])


def plot_cell_probabilities(path: str | Path, grid: CellGrid, p0: np.ndarray, p1: np.ndarray, title: str) -> None:
    """Fig. 8-12: probability to land in a grid cell, pre-HDA (left) and post-HDA (right)."""
    from matplotlib.colors import LogNorm

    plt = _pyplot()
    top = max(p0.max(), p1.max())
    norm = LogNorm(vmin=top * 1e-6, vmax=top)
    fig, axes = plt.subplots(1, 2, figsize=(11, 5), constrained_layout=True)
    for ax, p, label in zip(axes, (p0, p1), ("initial (pre-HDA), eq. 8.8", "post-HDA, eq. 8.9")):
        im = ax.imshow(np.where(p > 0, p, np.nan), extent=plot_extent(grid.transform, grid.shape), norm=norm,
                       cmap="viridis")
        ax.set_title(label)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    fig.colorbar(im, ax=axes, label=f"probability per {grid.cell_size:g} m cell")
    fig.suptitle(title)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_contours(path: str | Path, grid: CellGrid, p0: np.ndarray, p1: np.ndarray, hillshade: np.ndarray,
                  hillshade_extent: tuple[float, float, float, float], title: str) -> None:
    """Fig. 8-13: pre- and post-HDA dispersion contours (50/90/99 % mass) over the hillshade."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 7), constrained_layout=True)
    ax.imshow(hillshade, extent=hillshade_extent, cmap="gray")
    xc, yc = grid.centres()
    for p, colour, label in ((p0, "tab:orange", "pre-HDA"), (p1, "tab:cyan", "post-HDA")):
        levels = mass_levels(p)
        if levels.size:
            ax.contour(xc, yc, p, levels=levels, colors=colour, linewidths=1.0)
        ax.plot([], [], color=colour, label=f"{label} (99/90/50 % mass)")
    ext = plot_extent(grid.transform, grid.shape)
    ax.set_xlim(ext[0], ext[1])
    ax.set_ylim(ext[2], ext[3])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="upper right")
    ax.set_title(title)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_encounter(path: str | Path, rows: list[dict], title: str) -> None:
    """Fig. 8-14: probability to encounter slope >= x, roughness >= x, illumination <= x."""
    plt = _pyplot()
    names = list(dict.fromkeys(r["quantity"] for r in rows))
    fig, axes = plt.subplots(1, len(names), figsize=(4.5 * len(names), 4), constrained_layout=True)
    for ax, name in zip(np.atleast_1d(axes), names):
        sel = [r for r in rows if r["quantity"] == name]
        x = [r["threshold"] for r in sel]
        ax.step(x, [r["p_without_hda"] for r in sel], where="post", label="without HDA")
        ax.step(x, [r["p_with_hda"] for r in sel], where="post", label="with HDA")
        ax.set_xlabel(f"{name} threshold x [{sel[0]['threshold_unit'].replace('1', 'DN')}]")
        ax.set_ylabel(f"P({name} {sel[0]['direction']} x)")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle(title)
    fig.savefig(path, dpi=120)
    plt.close(fig)
