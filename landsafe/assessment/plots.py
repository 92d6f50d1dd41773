"""Figures of the assessment: failure-class overlays (Fig. 8-9) and eq. 1.3 contributions."""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import Mapping

import numpy as np
from affine import Affine

from landsafe.assessment.failure_maps import FIGURE_8_9_ORDER, MODE_LABELS, classify
from landsafe.raster import plot_extent

__all__ = ["NODATA_COLOR", "UNASSESSED_COLOR", "panel_images", "plot_failure_maps", "plot_contributions"]

#: Pixels without elevation data (terrain nodata) in a mode that has a failure model.
NODATA_COLOR = (1.0, 0.0, 1.0, 0.85)
#: Every pixel of a mode without a failure model: unassessed, never "no elevation data".
UNASSESSED_COLOR = (0.35, 0.45, 0.70, 0.85)

_MAX_PLOT_PX = 1200  # display decimation only; the GeoTIFFs keep full resolution


def _stride(shape) -> int:
    return max(1, int(np.ceil(max(shape) / _MAX_PLOT_PX)))


def _class_colors(n_classes: int):
    """RGBA per class: 0 magenta (no data), 1 transparent, then yellow .. red (Fig. 8-9)."""
    from matplotlib import colormaps

    colors = np.zeros((n_classes + 1, 4))
    colors[0] = NODATA_COLOR
    if n_classes >= 2:
        ramp = colormaps["autumn_r"](np.linspace(0.0, 1.0, n_classes - 1))  # yellow -> red
        colors[2:] = ramp
        colors[2:, 3] = 0.75
    return colors


def panel_images(maps: Mapping[str, np.ndarray], thresholds, fits: Mapping[str, str] | None = None,
                 unassessed=(), bound_only=()) -> dict[str, tuple[np.ndarray, str]]:
    """RGBA image and title of every Fig. 8-9 panel, the data :func:`plot_failure_maps` draws.

    A mode in ``unassessed`` (no failure model) is drawn all in :data:`UNASSESSED_COLOR`, never in
    the no-elevation-data colour; its title says so. A mode in ``bound_only`` gets a title note.
    Each title states what was fitted and on how many samples (``fits``, ``fit_description``).
    """
    fits = fits or {}
    colors = _class_colors(len(thresholds) + 1)
    out = {}
    for name in [m for m in FIGURE_8_9_ORDER if m in maps] + (["any"] if "any" in maps else []):
        m = np.asarray(maps[name], dtype=float)
        if name in unassessed:
            rgba = np.broadcast_to(np.asarray(UNASSESSED_COLOR), m.shape + (4,)).copy()
        else:
            rgba = colors[classify(m, thresholds)]
        note = fits.get(name, "unassessed: no failure model" if name in unassessed else "")
        if name in bound_only and "bound only" not in note:
            note = f"bound only (no exceedance observed); {note}"
        out[name] = (rgba, MODE_LABELS[name] + (f"\n{textwrap.fill(note, 62)}" if note else ""))
    return out


def plot_failure_maps(maps: Mapping[str, np.ndarray], transform: Affine, thresholds, path: str | Path, *,
                      hillshade: np.ndarray | None = None, window: tuple[slice, slice] | None = None,
                      title: str = "", dpi: int = 150, fits: Mapping[str, str] | None = None,
                      unassessed=(), bound_only=()) -> None:
    """Fig. 8-9: classes of P_fail per mode (a)-(e) and composite (f) over the hillshade.

    ``window`` (rows, cols), e.g. from ``landsafe.raster.zone_window``, crops to the landing zone as the
    thesis's figure does; the GeoTIFFs keep the whole DTM. ``fits``, ``unassessed`` and
    ``bound_only`` (``failure_maps.json``) label the panels (:func:`panel_images`).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    names = [m for m in FIGURE_8_9_ORDER if m in maps] + (["any"] if "any" in maps else [])
    rows, cols = window if window is not None else (slice(None), slice(None))
    shape = np.shape(np.asarray(maps[names[0]])[rows, cols])
    k = _stride(shape)
    panels = panel_images({n: np.asarray(maps[n])[rows, cols][::k, ::k] for n in names}, thresholds, fits,
                          unassessed, bound_only)
    if hillshade is not None:
        hillshade = np.asarray(hillshade)[rows, cols]
    ext = plot_extent(transform, np.shape(maps[names[0]]), (rows, cols))
    colors = _class_colors(len(thresholds) + 1)
    fig, axes = plt.subplots(2, 3, figsize=(13, 9.0), constrained_layout=True)
    for ax, name, letter in zip(axes.ravel(), names, "abcdef"):
        if hillshade is not None:
            ax.imshow(hillshade[::k, ::k], cmap="gray", extent=ext, interpolation="nearest")
        rgba, panel_title = panels[name]
        ax.imshow(rgba, extent=ext, interpolation="nearest")
        ax.set_title(f"({letter}) {panel_title}", fontsize=8)
        ax.set_xlabel("easting [m]", fontsize=8)
        ax.set_ylabel("northing [m]", fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in axes.ravel()[len(names):]:
        ax.set_axis_off()
    labels = [f"P_fail <= {thresholds[0]:g} (no colour)"]
    labels += [f"P_fail <= {t:g}" for t in thresholds[1:]] + [f"P_fail > {thresholds[-1]:g}"]
    handles = [Patch(facecolor=colors[i + 1] if i else (1, 1, 1, 0), edgecolor="k", label=lab)
               for i, lab in enumerate(labels)] + [Patch(facecolor=colors[0], label="no elevation data")]
    if any(n in unassessed for n in names):
        handles.append(Patch(facecolor=UNASSESSED_COLOR, label="unassessed: no failure model"))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, bbox_to_anchor=(0.5, -0.04))
    if title:
        fig.suptitle(title)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)


def plot_contributions(p_fail_cells: np.ndarray, assessed: np.ndarray, dispersions: Mapping[str, np.ndarray],
                       transform: Affine, path: str | Path, *, title: str = "", dpi: int = 150) -> None:
    """Per-cell terms P_land,i * P_fail|i of eq. 1.3 for P0 and P1, and the unassessed mass."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    ext = plot_extent(transform, np.shape(p_fail_cells))
    f = np.where(assessed > 0, p_fail_cells, 0.0)
    fig, axes = plt.subplots(1, len(dispersions), figsize=(6 * len(dispersions), 5.2), constrained_layout=True,
                             squeeze=False)
    terms = {k: p * assessed * f for k, p in dispersions.items()}
    positive = np.concatenate([t[t > 0] for t in terms.values()] + [np.array([1e-12])])
    vmax = float(positive.max())
    vmin = max(vmax * 1e-6, float(positive.min()))
    for ax, (name, term) in zip(axes.ravel(), terms.items()):
        im = ax.imshow(np.where(term > 0, term, np.nan), extent=ext, norm=LogNorm(vmin=vmin, vmax=vmax),
                       cmap="inferno_r", interpolation="nearest")
        unassessed = dispersions[name] * (1.0 - assessed) > 0
        if unassessed.any():  # landing mass on cells without terrain data, never counted safe
            overlay = np.zeros(unassessed.shape + (4,))
            overlay[unassessed] = (1.0, 0.0, 1.0, 0.6)
            ax.imshow(overlay, extent=ext, interpolation="nearest")
        label = "without HDA (P0)" if name == "p0" else "with HDA (P1)" if name == "p1" else name
        ax.set_title(f"P_land x P_fail (any failure), {label}\nsum = {term.sum():.3g}; "
                     f"magenta: landing mass without terrain data", fontsize=9)
        ax.set_xlabel("easting [m]", fontsize=8)
        ax.set_ylabel("northing [m]", fontsize=8)
        fig.colorbar(im, ax=ax, shrink=0.8, label="probability per cell")
    if title:
        fig.suptitle(title)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
