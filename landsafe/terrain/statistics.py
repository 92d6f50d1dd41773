"""Site statistics and plots of the slope/roughness rasters, in the manner of Figs. 7-13..7-15, 8-3.

* :func:`raster_statistics` -- one row per output and region (site, landing zone): valid
  fraction, mean, std, min/max and the 5/10/50/90/95 % and configured quantiles (Fig. 7-15 quotes
  90 % quantiles) over the site and its landing zone (8.1: 1 x 1 km^2;
  ``landsafe.raster.zone_window``);
* :func:`plot_maps`, :func:`plot_distributions` -- maps and magnitude-frequency distributions.
"""

from __future__ import annotations

import math

import numpy as np

from landsafe.raster import plot_extent

__all__ = ["raster_statistics", "STATISTICS_UNITS", "STATISTICS_DESCRIPTIONS", "plot_maps",
           "plot_distributions"]

PERCENTILES = (5, 10, 50, 90, 95)


_ROW_UNIT = "see column 'units'"
STATISTICS_UNITS = {"quantity": "1", "region": "1", "units": "1", "valid_fraction": "1", "mean": _ROW_UNIT,
                    "std": _ROW_UNIT, "min": _ROW_UNIT, "max": _ROW_UNIT, **{f"p{q:02d}": _ROW_UNIT for q in PERCENTILES},
                    "quantile": "1", "at_quantile": _ROW_UNIT}
"""Units of the statistics table: value columns carry the unit of the row's quantity (``units``)."""
STATISTICS_DESCRIPTIONS = {
    "quantity": "output raster (eq. 7.7, 7.8, 7.10, 7.13; eta)", "region": "site = whole DTM, landing_zone = 8.1 zone",
    "units": "unit of the value columns of this row", "valid_fraction": "fraction of nodes with a value (not nodata)",
    **{f"p{q:02d}": f"{q} % quantile" for q in PERCENTILES}, "quantile": "configured quantile (terrain.quantile)",
    "at_quantile": "value at the configured quantile (Fig. 7-15: 90 %)"}


def raster_statistics(arrays: dict[str, tuple[np.ndarray, str]], regions: dict[str, tuple[slice, slice]],
                      quantile: float) -> list[dict]:
    """Rows of statistics.csv: ``arrays`` maps name -> (values, units); NaN = nodata."""
    rows = []
    for region, (rs, cs) in regions.items():
        for name, (values, units) in arrays.items():
            v = values[rs, cs]
            valid = v[np.isfinite(v)]
            row = {"quantity": name, "region": region, "units": units,
                   "valid_fraction": float(valid.size / v.size) if v.size else 0.0}
            if valid.size:
                pct = np.percentile(valid, PERCENTILES)
                row.update(mean=float(valid.mean()), std=float(valid.std()), min=float(valid.min()),
                           max=float(valid.max()), **{f"p{q:02d}": float(x) for q, x in zip(PERCENTILES, pct)},
                           quantile=quantile, at_quantile=float(np.quantile(valid, quantile)))
            else:
                row.update(mean=math.nan, std=math.nan, min=math.nan, max=math.nan,
                           **{f"p{q:02d}": math.nan for q in PERCENTILES}, quantile=quantile, at_quantile=math.nan)
            rows.append(row)
    return rows


def plot_maps(path, arrays, transform, lz, title: str) -> None:
    """Slope, roughness and sigma maps of the site with the landing zone outlined (Figs. 7-13, 7-14, 8-3)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    styles = {"slope": ("viridis", (0, 30)), "slope_sigma": ("magma", None), "roughness": ("RdBu_r", (-0.5, 0.5)),
              "roughness_sigma": ("magma", None)}
    names = [n for n in styles if n in arrays]
    fig, axes = plt.subplots(2, len(names), figsize=(4.2 * len(names), 8), constrained_layout=True)
    shape = next(iter(arrays.values()))[0].shape
    for k, name in enumerate(names):
        values, units = arrays[name]
        cmap, lims = styles[name]
        if lims is None:
            finite = values[np.isfinite(values)]
            lims = (0.0, float(np.percentile(finite, 99))) if finite.size else (0.0, 1.0)
        for row, (rs, cs) in enumerate([(slice(None), slice(None)), lz]):
            ax = axes[row, k]
            shown = values[rs, cs]
            step = max(1, max(shown.shape) // 1200)  # display only: no more pixels than the figure has
            im = ax.imshow(shown[::step, ::step], cmap=cmap, vmin=lims[0], vmax=lims[1],
                           extent=plot_extent(transform, shape, (rs, cs), scale=1e3), interpolation="nearest")
            ax.set_title(f"{name} [{units}]" + (" - landing zone" if row else ""), fontsize=9)
            ax.set_xlabel("x [km]")
            ax.set_ylabel("y [km]")
            fig.colorbar(im, ax=ax, shrink=0.8)
            if row == 0:
                e = plot_extent(transform, shape, lz, scale=1e3)
                ax.add_patch(Rectangle((e[0], e[2]), e[1] - e[0], e[3] - e[2], fill=False, ec="k", lw=1.2))
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_distributions(path, arrays, regions, quantile: float, title: str) -> None:
    """Magnitude-frequency distributions (histograms + cumulative) with the quantile marked (Fig. 7-15)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [n for n in ("slope", "roughness", "slope_sigma", "roughness_sigma") if n in arrays]
    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names), 3.8), constrained_layout=True)
    for ax, name in zip(np.atleast_1d(axes), names):
        values, units = arrays[name]
        twin = ax.twinx()
        for region, (rs, cs) in regions.items():
            v = values[rs, cs]
            v = v[np.isfinite(v)]
            if not v.size:
                continue
            lo, hi = np.percentile(v, [0.5, 99.5])
            if name == "roughness":
                lo = min(lo, -hi)
            bins = np.linspace(lo, hi if hi > lo else lo + 1.0, 80)
            ax.hist(v, bins=bins, density=True, histtype="step", label=region)
            srt = np.sort(v)
            twin.plot(srt, np.arange(1, srt.size + 1) / srt.size, lw=0.8, ls="--")
            q = float(np.quantile(v, quantile))
            ax.axvline(q, lw=0.8, color="k", ls=":")
            ax.annotate(f"{region} {quantile:.0%}: {q:.3g}", (q, 0), xytext=(3, 3 + 12 * list(regions).index(region)),
                        textcoords="offset points", fontsize=7)
        ax.set_xlabel(f"{name} [{units}]")
        ax.set_ylabel("frequency density")
        twin.set_ylabel("cumulative fraction")
        twin.set_ylim(0, 1)
        ax.legend(fontsize=7, loc="upper right")
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)
