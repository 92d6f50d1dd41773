"""Failure models P_fail(slope) of an analysis group (thesis 6.3.2, 6.4, 8.2): the failure-map input.

From the per-case statistics of a group (one case per slope):

* ``instability``: a lognormal (default, 6.3.2 / Table 8-4) or Weibull CDF of the slope fitted
  by QQ regression (``kind: "cdf"``);
* ``primary_stroke``, ``secondary_tension``, ``secondary_compression``: the exponential trend
  of eq. 6.21 / 8.3 (``kind: "trend"``; 6.4.3: no distribution fits);
* ``ground_contact``: the normal clearance distribution of the flat reference case (eq. 8.4,
  ``kind: "clearance_normal"``; its mean and std are the QQ-regression estimates of 6.18).

The points are the confidence bounds of eq. 6.10 (``bound: "upper95"``, as in 8.2) or the
nominal estimates (``statistics.failure_model_bound``). The bound of a case is never 0: with no
or few exceedances it is the exact binomial bound (``landsafe.stats.exceedance``), so a limit
that was never exceeded in any case still gets a conservative model, a trend fitted to the
bounds as Fig. 8-6 is fitted to 95 % data (SPEC-INDEX). Such a model has ``bound_only: true``
(no exceedance observed; its P is an upper bound, P_safe from it a lower bound); with
``failure_model_bound: nominal`` a mode without exceedances falls back to the bounds. When the
instability CDF cannot be fitted to the points (e.g. none unstable: the bounds are flat), the
mode takes the trend of the same points (``kind: "trend"``, ``cdf_error``). Every model records
``n_exceedances`` (summed over the cases) and the smallest per-case ``n`` and ``ess``. A mode is
``{"kind": "none", "reason": ...}`` only when no case of the group has data for it.

Weibull parameters are written as shape ``k`` and scale ``lambda`` (deg),
F = 1 - exp(-(S/lambda)^k); ``lambda_eq_6_20`` is the thesis's lambda of F = 1 - exp(-lambda S^tau)
(Table 6-4).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from landsafe.campaigns.cases import parse_case
from landsafe.schema import typed
from landsafe.stats.config import StatisticsConfig
from landsafe.stats.probability_curve import FitError, fit_probability_curve
from landsafe.stats.trend import fit_trend

__all__ = ["build_failure_model", "group_counts", "group_points", "clearance_case_of", "TREND_MODES"]

TREND_MODES = ("primary_stroke", "secondary_tension", "secondary_compression")


def clearance_case_of(group: Mapping) -> str | None:
    """The case whose clearance gives the group's ground-contact model (8.2.3)."""
    if group.get("clearance_case"):
        return group["clearance_case"]
    if group.get("feature", "F") == "F":
        from landsafe.campaigns.cases import group_cases
        return group_cases(group)[0]
    return None


def group_points(records: Sequence[Mapping], mode: str, bound: str) -> tuple[list[float], list[float]]:
    """(slopes in deg, P) of one mode over a group's case records, sorted by slope."""
    key = "upper_bound" if bound == "upper95" else "estimate"
    pts = []
    for rec in records:
        m = rec["modes"].get(mode, {})
        if m.get("status") == "ok":
            pts.append((float(parse_case(rec["case"]).slope_deg), float(m[key])))
    pts.sort()
    return [p[0] for p in pts], [p[1] for p in pts]


def group_counts(records: Sequence[Mapping], mode: str) -> dict:
    """Observed exceedances summed over a group's cases and the smallest per-case N and ESS."""
    ok = [rec["modes"][mode] for rec in records if rec["modes"].get(mode, {}).get("status") == "ok"]
    if not ok:
        return {"n_exceedances": 0, "n": 0, "ess": 0.0}
    # records written before n_exceeding existed carry the unweighted fraction of N
    return {"n_exceedances": int(sum(m.get("n_exceeding", round(m["unweighted_estimate"] * m["n"])) for m in ok)),
            "n": int(min(m["n"] for m in ok)), "ess": float(min(m["ess"] for m in ok))}


def _points(records, mode, settings) -> tuple[list[float], list[float], str, dict]:
    """Slopes, P and the bound they are (``nominal`` falls back to ``upper95`` with no exceedance)."""
    counts = group_counts(records, mode)
    bound = settings.failure_model_bound
    if bound == "nominal" and counts["n_exceedances"] == 0:
        bound = "upper95"
    slopes, p = group_points(records, mode, bound)
    return slopes, p, bound, {**counts, "bound_only": counts["n_exceedances"] == 0}


def _curve(slopes, p, family, settings) -> dict:
    c = fit_probability_curve(slopes, p, family, min_points=settings.min_fit_points)
    d = c.to_dict()
    if family == "lognormal":
        params = {"mu": c.params["mu_L"], "sigma": c.params["sigma"], "median": c.params["median"]}
    else:
        params = {"k": c.params["tau"], "lambda": c.params["scale"], "lambda_eq_6_20": c.params["lambda"]}
    return {"kind": "cdf", "family": family, "params": params, "slope_unit": "deg", "points": d["points"],
            "gof": d["gof"], "residuals": d["residuals"], "excluded": d["excluded"]}


def _instability(records, settings) -> dict:
    slopes, p, bound, counts = _points(records, "instability", settings)
    families = ["lognormal", "weibull"] if settings.instability_family == "best" else [settings.instability_family]
    fits, errors = [], []
    if counts["bound_only"]:  # flat zero-failure bounds carry no CDF shape
        errors.append("no unstable touchdown observed: the points are zero-failure bounds")
    else:
        for fam in families:
            try:
                fits.append(_curve(slopes, p, fam, settings))
            except FitError as exc:
                errors.append(f"{fam}: {exc}")
    if not fits:
        trend = _trend_of(slopes, p, bound, counts, settings)
        return trend if trend["kind"] == "none" else {**trend, "cdf_error": "; ".join(errors)}
    best = max(fits, key=lambda f: f["gof"]["r"])
    best.update(bound=bound, **counts)
    # the other set (nominal vs bound) for comparison, as Tables 6-4 / 6-5 give both
    other = "nominal" if bound == "upper95" else "upper95"
    try:
        s2, p2 = group_points(records, "instability", other)
        best["alternative"] = {**_curve(s2, p2, best["family"], settings), "bound": other}
    except FitError as exc:
        best["alternative"] = {"kind": "none", "reason": str(exc), "bound": other}
    return best


def _trend_of(slopes, p, bound, counts, settings) -> dict:
    try:
        t = fit_trend(slopes, p, min_points=max(2, settings.min_fit_points))
    except FitError as exc:
        return {"kind": "none", "reason": str(exc), "points": [[s, q] for s, q in zip(slopes, p)], **counts}
    d = t.to_dict()
    return {"kind": "trend", "a": t.a, "b": t.b, "slope_unit": "deg", "points": d["points"], "gof": d["gof"],
            "residuals": d["residuals"], "excluded": d["excluded"], "bound": bound, **counts}


def _trend(records, mode, settings) -> dict:
    slopes, p, bound, counts = _points(records, mode, settings)
    return _trend_of(slopes, p, bound, counts, settings)


def _clearance(record: Mapping | None, case_id: str | None) -> dict:
    if record is None:
        return {"kind": "none", "reason": "the group names no flat clearance case (analysis_groups[].clearance_case)"}
    cand = record.get("distributions", {}).get("ground_clearance", {}).get("candidates", {}).get("normal")
    if not cand or cand.get("status") != "ok":
        why = cand.get("reason", "not identified") if cand else "no ground_clearance data"
        return {"kind": "none", "reason": f"normal clearance of {case_id}: {why}"}
    return {"kind": "clearance_normal", "mean": cand["params"]["mu"], "std": cand["params"]["sigma"], "units": "m",
            "case": case_id, "gof": {"r": cand["r"]}, "n": int(record.get("n_samples", 0)),
            "ess": float(record.get("ess", 0.0))}


def build_failure_model(group: Mapping, records: Sequence[Mapping], clearance_record: Mapping | None = None,
                        settings: StatisticsConfig | Mapping | None = None) -> dict:
    """The failure-model record of a group (``results/failure_models/{group}.json``)."""
    from landsafe.campaigns.config import AnalysisGroup

    settings = typed(settings, StatisticsConfig)
    group = typed(group, AnalysisGroup).model_dump()
    modes = {"instability": _instability(records, settings)}
    for mode in TREND_MODES:
        modes[mode] = _trend(records, mode, settings)
    modes["ground_contact"] = _clearance(clearance_record, clearance_case_of(group))
    return {"group": group["name"], "lander": group["lander"], "feature": group.get("feature", "F"),
            "soil": group.get("soil", "R"), "gravity": group.get("gravity", "L"),
            "cases": [r["case"] for r in records], "confidence": settings.confidence, "modes": modes}
