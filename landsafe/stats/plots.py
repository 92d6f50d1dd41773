"""Figures of the statistics stage: ECDFs (Fig. 6-10), QQ plots (Fig. 6-11), P_fail(slope) (Fig. 6-14/6-15/6-18/6-21..23)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from landsafe.campaigns.shards import STATUS_FLAGS  # noqa: E402
from landsafe.io import atomic_output  # noqa: E402
from landsafe.stats.case_statistics import FAILURE_MODES, MEASURE_SUPPORT  # noqa: E402
from landsafe.stats.distribution_identification import identify_distribution  # noqa: E402
from landsafe.stats.failure_models import group_points  # noqa: E402
from landsafe.stats.weighted_ecdf import weighted_ecdf  # noqa: E402

__all__ = ["plot_case_ecdf", "plot_case_qq", "plot_failure_model"]


def _save(fig, path) -> None:
    with atomic_output(path) as tmp:
        fig.savefig(tmp, format="png", dpi=110)
    plt.close(fig)


def _measures(ds) -> list[str]:
    return [m for m, _ in FAILURE_MODES.values() if m in ds]


def plot_case_ecdf(ds, weights, record: Mapping, path: str | Path) -> None:
    """Unweighted vs weighted ECDF and the identified CDF per measure, with the limit (Fig. 6-10)."""
    measures = _measures(ds)
    fig, axes = plt.subplots(1, max(1, len(measures)), figsize=(4 * max(1, len(measures)), 3.4), squeeze=False)
    failed = ds["status"].values == STATUS_FLAGS["failed"]
    for ax, measure in zip(axes[0], measures):
        y = np.where(failed, np.nan, ds[measure].values.astype(float))
        if np.all(np.isnan(y)):
            ax.set_title(f"{measure}: no data")
            continue
        for w, label in ((None, "unweighted (uniform)"), (weights, "weighted (GNC, eq. 6.17)")):
            try:
                e = weighted_ecdf(y, w)
            except ValueError:
                continue
            ax.step(e.x, e.F, where="post", label=label)
        best = record["distributions"].get(measure, {}).get("best")
        if best:
            fit = identify_distribution(y, weights, MEASURE_SUPPORT[measure]).candidates[best].frozen()
            xs = np.linspace(np.nanmin(y), np.nanmax(y), 200)
            ax.plot(xs, fit.cdf(xs), "k--", label=f"identified {best}")
        mode = next(m for m, (meas, _) in FAILURE_MODES.items() if meas == measure)
        limit = record["modes"][mode].get("limit")
        if limit is not None and np.isfinite(limit):
            ax.axvline(limit, color="r", lw=0.8, label="limit of function")
        ax.set_xlabel(f"{measure} [{ds[measure].attrs.get('units', '')}]")
        ax.set_ylabel("F(y)")
        ax.set_ylim(0, 1)
        ax.legend(fontsize=6)
    fig.suptitle(f"{record.get('case', '')}: empirical CDFs (eq. 6.9)")
    fig.tight_layout()
    _save(fig, path)


def plot_case_qq(ds, weights, record: Mapping, path: str | Path) -> None:
    """QQ plots of each measure for the normal, lognormal and Weibull candidates (Fig. 6-11)."""
    measures = _measures(ds)
    cands = ("normal", "lognormal", "weibull")
    fig, axes = plt.subplots(max(1, len(measures)), 3, figsize=(10, 2.6 * max(1, len(measures))), squeeze=False)
    failed = ds["status"].values == STATUS_FLAGS["failed"]
    for row, measure in zip(axes, measures):
        y = np.where(failed, np.nan, ds[measure].values.astype(float))
        ident = identify_distribution(y, weights, MEASURE_SUPPORT[measure], candidates=cands)
        for ax, name in zip(row, cands):
            c = ident.candidates[name]
            ax.set_title(f"{measure}: {name} ({c.status}{'' if np.isnan(c.r) else f', r={c.r:.3f}'})", fontsize=7)
            if c.qq_x.size:
                ax.plot(c.qq_x, c.qq_y, ".", ms=3)
            units = ds[measure].attrs.get("units", "")
            ax.set_xlabel(f"{measure} [{units}]" if name == "normal" else f"ln({measure} / {units})", fontsize=7)
            ax.set_ylabel("ln(-ln(1-F))" if name == "weibull" else "Phi^-1(F)", fontsize=7)
            if c.status == "ok":
                xs = np.linspace(c.qq_x.min(), c.qq_x.max(), 2)
                fit = np.polyfit(c.qq_x, c.qq_y, 1)
                ax.plot(xs, np.polyval(fit, xs), "k-", lw=0.8)
    fig.suptitle(f"{record.get('case', '')}: QQ plots (eq. 6.18-6.20)")
    fig.tight_layout()
    _save(fig, path)


def plot_failure_model(model: Mapping, records: Sequence[Mapping], path: str | Path) -> None:
    """P_fail(slope) per mode: nominal and bound points with the estimate curve and its 95 % bound.

    The bound points are never 0 (the zero-failure bound, ``landsafe.stats.exceedance``), so they
    show on the log axis; a bound-only mode, a refused fit say so in the title.
    """
    from landsafe.stats.failure_models import spec_curve

    modes = [m for m in model["modes"] if m != "ground_contact"]
    fig, axes = plt.subplots(1, len(modes), figsize=(4 * len(modes), 3.4), squeeze=False)
    for ax, mode in zip(axes[0], modes):
        spec = model["modes"][mode]
        for bound, marker in (("nominal", "o"), ("upper95", "^")):
            s, p = group_points(records, mode, bound)
            ax.plot(s, p, marker, ls="none", label=f"per case ({bound})")
        s_all, _ = group_points(records, mode, "nominal")
        if s_all and spec.get("kind") != "none":
            xs = np.linspace(max(0.5, min(s_all) - 5), max(s_all) + 5, 200)
            ax.plot(xs, spec_curve(spec.get("estimate", spec), xs), "k-", label=f"estimate ({spec.get('fit', '')})")
            ax.plot(xs, spec_curve(spec.get("upper", spec), xs), "k--", label="95 % bound")
            ax.set_yscale("log")
        note = (", bound only: no exceedance observed" if spec.get("bound_only")
                else ", fit refused" if spec.get("fit_rejected") else "")
        size = f"; N >= {spec['n']}, ESS >= {spec['ess']:.0f}" if spec.get("n") else ""
        ax.set_title(f"{mode} ({spec.get('kind')}{note}{size})", fontsize=7)
        ax.set_xlabel("slope [deg]")
        ax.set_ylabel("P_fail")
        ax.legend(fontsize=6)
    fig.suptitle(f"{model['group']}: failure probability vs slope")
    fig.tight_layout()
    _save(fig, path)
