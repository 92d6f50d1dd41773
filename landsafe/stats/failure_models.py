"""Failure models P_fail(slope) of an analysis group (thesis 6.3.2, 6.4, 8.2): the failure-map input.

``statistics.curve_fit: mle`` (default, SPEC-INDEX "6.2 sampling and 6.10 bounds"): every curve
is fitted by weighted maximum likelihood to all touchdowns of the group's slope cases
(:mod:`landsafe.stats.failure_curve`): the lognormal CDF of eq. 8.1 for instability (or the
Weibull, ``instability_family``), the trend a e^(b S) of eq. 6.21 for the strokes, with a
bootstrap 95 % band. A mode without any failure in the group, or whose fit is refused
(parameters outside the data's range, too few slopes), takes the **per-case bound model**
(``kind: "case_bounds"``): the per-case estimates and 95 % bounds of the case records,
interpolated linearly in slope and held at the nearest tested slope beyond the ends
(``bound_only: true`` without failures, ``fit_rejected`` with the refusal's message).
"Any failure" of the slope modes is counted per touchdown and fitted the same way (the trend
family): ``joint`` of the model, with the per-case check against the product rule.

Every mode model carries two map specs, ``estimate`` and ``upper`` (the 95 % bound), each a
``cdf`` / ``trend`` / ``table`` (slope_deg, p) or, for ground contact, ``clearance_normal`` /
``clearance_box`` spec, so the safety table has one kind of number per column.

``statistics.curve_fit: qq95`` keeps the thesis's practice, described next: QQ regression on the
per-case points; ``estimate`` is the fit to the nominal points, ``upper`` the fit to the 95 %
points.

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

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from landsafe.campaigns.cases import parse_case
from landsafe.schema import typed
from landsafe.stats.config import StatisticsConfig
from landsafe.stats.failure_curve import CaseFailures, CurveRejected, check_curve, fit_failure_curve
from landsafe.stats.probability_curve import FitError, fit_probability_curve
from landsafe.stats.case_statistics import FAILURE_MODES as FAILURE_MODES_ALL, JOINT, SLOPE_MODES
from landsafe.stats.trend import fit_trend

__all__ = ["build_failure_model", "campaign_touchdowns", "group_counts", "group_points", "clearance_case_of",
           "spec_curve", "TREND_MODES", "GroupTouchdowns"]

log = logging.getLogger("landsafe.stats.failure_models")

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


@dataclass(frozen=True)
class GroupTouchdowns:
    """The touchdowns of one case of a group, as the MLE fits need them.

    ``weights``: importance weights of the kept touchdowns (eq. 6.17; ``stats.weights``);
    ``failures``: mode (and ``"any"``) -> bool per kept touchdown
    (:func:`landsafe.stats.case_statistics.mode_indicators`, ``joint_indicator``); ``clearance``: the ground
    clearance (m) of the kept touchdowns, NaN for failed runs (the ground-contact band).
    """

    case: str
    slope_deg: float
    weights: np.ndarray
    failures: Mapping[str, np.ndarray]
    clearance: np.ndarray | None = None


def campaign_touchdowns(ds, record: Mapping, gnc=None, settings: StatisticsConfig | Mapping | None = None
                        ) -> GroupTouchdowns:
    """:class:`GroupTouchdowns` of a campaign and its case record: the weights p / q and the mode
    indicators of ``stats.case_statistics`` (limits from the record), the joint indicator, the
    clearance; runs left out by ``failed_runs: exclude`` are dropped."""
    from landsafe.campaigns.shards import STATUS_FLAGS
    from landsafe.stats.case_statistics import case_sampling, joint_indicator, mode_indicators

    settings = typed(settings, StatisticsConfig)
    weights = case_sampling(ds, gnc).weights
    limits = {m: float(r["limit"]) for m, r in record.get("modes", {}).items() if r.get("status") == "ok"}
    indicators = {m: v for m, v in mode_indicators(ds, {**dict.fromkeys(FAILURE_MODES_ALL, 0.0), **limits},
                                                   settings.failed_runs).items() if m in limits}
    joint = joint_indicator(indicators)
    if joint is not None:
        indicators[JOINT] = joint
    crashed = ds["status"].values == STATUS_FLAGS["failed"]
    kept = ~crashed if settings.failed_runs == "exclude" else np.ones(crashed.shape, bool)
    failures = {m: v[kept] > 0 for m, v in indicators.items()}
    clearance = None
    if "ground_clearance" in ds:
        clearance = np.where(crashed, np.nan, ds["ground_clearance"].values.astype(float))[kept]
    case = record.get("case") or ds.attrs.get("case_id", "")
    return GroupTouchdowns(case, float(parse_case(case).slope_deg), weights[kept], failures, clearance)


def _curve_spec(family: str, params: Mapping) -> dict:
    if family == "trend":
        return {"kind": "trend", "a": float(params["a"]), "b": float(params["b"]), "slope_unit": "deg"}
    if family == "lognormal":
        prm = {k: float(params[k]) for k in ("mu", "sigma", "median")}
    else:
        prm = {"k": float(params["k"]), "lambda": float(params["lambda"]),
               "lambda_eq_6_20": float(params["lambda"]) ** -float(params["k"])}
    return {"kind": "cdf", "family": family, "params": prm, "slope_unit": "deg"}


def spec_curve(spec: Mapping, slope_deg) -> np.ndarray:
    """P(S) of an ``estimate`` / ``upper`` spec at slopes ``slope_deg`` (deg), without the eq. 8.2 slope bound."""
    s = np.asarray(slope_deg, float)
    kind = spec.get("kind")
    if kind == "table":
        return np.interp(s, spec["slope_deg"], spec["p"])
    if kind == "trend":
        return np.minimum(spec["a"] * np.exp(spec["b"] * s), 1.0)
    if kind == "cdf":
        from scipy import stats

        prm = spec["params"]
        dist = (stats.lognorm(s=prm["sigma"], scale=np.exp(prm["mu"])) if spec["family"] == "lognormal"
                else stats.weibull_min(c=prm["k"], scale=prm["lambda"]))
        return dist.cdf(s)
    return np.full(s.shape, np.nan)


def _table(slopes, p) -> dict:
    return {"kind": "table", "slope_deg": [float(s) for s in slopes], "p": [float(q) for q in p], "slope_unit": "deg"}


def _case_bounds(points: Sequence[tuple[float, float, float]], counts: Mapping, why: str | None) -> dict:
    """The per-case bound model: per-case estimates and 95 % bounds, linear in slope (module doc)."""
    pts = sorted(points)
    model = {"kind": "case_bounds", "fit": "case_bounds", "points": [list(map(float, p)) for p in pts],
             "estimate": _table([p[0] for p in pts], [p[1] for p in pts]),
             "upper": _table([p[0] for p in pts], [p[2] for p in pts]), **counts}
    if why:
        model["fit_rejected"] = why
    return model


def _mode_points(records: Sequence[Mapping], mode: str) -> list[tuple[float, float, float]]:
    """(slope, estimate, 95 % bound) of a mode (or ``"any"``: the records' ``joint``) per case."""
    out = []
    for rec in records:
        m = rec.get("joint", {}) if mode == JOINT else rec["modes"].get(mode, {})
        if m.get("status") == "ok":
            out.append((float(parse_case(rec["case"]).slope_deg), float(m["estimate"]), float(m["upper_bound"])))
    return out


def _mle_mode(group: str, mode: str, families: Sequence[str], records, touchdowns, settings) -> dict:
    """One mode by weighted maximum likelihood over the touchdowns, else the per-case bound model."""
    cases = [CaseFailures(t.slope_deg, t.weights, t.failures[mode], t.case) for t in touchdowns if mode in t.failures]
    n_fail = int(sum(int(c.failed.sum()) for c in cases))
    counts = {"n_exceedances": n_fail, "n": int(min((c.n for c in cases), default=0)),
              "ess": float(min((rec.get("ess", 0.0) for rec in records), default=0.0)), "bound_only": n_fail == 0}
    points = _mode_points(records, mode)
    if not cases:
        return {"kind": "none", "reason": f"group {group}: mode {mode} was measured in no case", **counts}
    if n_fail == 0:
        return _case_bounds(points, counts, None)
    where = f"group {group} mode {mode}"
    fits, errors = [], []
    for family in families:
        try:
            fits.append(fit_failure_curve(cases, family, settings.confidence, settings.curve_bootstrap_samples,
                                          settings.curve_bootstrap_seed, where, max(2, settings.min_fit_points)))
        except CurveRejected as exc:
            errors.append(str(exc))
    if not fits:
        why = "; ".join(errors) + " -> per-case bound model"
        log.warning("%s", why)
        return _case_bounds(points, counts, why)
    fit = max(fits, key=lambda f: f.loglik)
    est = _curve_spec(fit.family, fit.params)
    d = fit.to_dict()
    band = d["upper_band"]
    return {**est, "fit": "mle", "estimate": est, "upper": _table(band["slope_deg"], band["p"]),
            "bootstrap": {k: band[k] for k in ("confidence", "method", "n_boot", "seed")},
            "loglik": fit.loglik, "cases": d["cases"], "case_points": [list(p) for p in sorted(points)],
            **({"refused": errors} if errors else {}), **counts}


def _clearance_band(model: dict, touchdowns: GroupTouchdowns | None, settings) -> dict:
    """``upper`` of the ground-contact model: a bootstrap box for the 6.18 normal fit of the clearance.

    P_contact (eq. 8.7) falls with the mean and is monotone in the std for a fixed mean, so its
    largest value over the box [mean_lo, inf) x [std_lo, std_hi] (each side at (1 + c) / 2,
    Bonferroni: both hold together with >= c) is at mean_lo and one end of the std interval.
    """
    from landsafe.stats.distribution_identification import identify_distribution

    if model.get("kind") != "clearance_normal" or touchdowns is None or touchdowns.clearance is None:
        return model
    y, w = touchdowns.clearance, touchdowns.weights
    rng = np.random.default_rng(np.random.SeedSequence([settings.curve_bootstrap_seed, 0x6763]))
    est = []
    for _ in range(settings.curve_bootstrap_samples):
        idx = rng.integers(0, y.size, y.size)
        cand = identify_distribution(y[idx], w[idx], support="real", candidates=("normal",)).candidates["normal"]
        if cand.status == "ok":
            est.append((cand.params["mu"], cand.params["sigma"]))
    if len(est) < 20:
        return {**model, "upper_error": "too few bootstrap resamples with a normal clearance fit"}
    mu, sd = np.array(est).T
    side = (1.0 + settings.confidence) / 2.0
    upper = {"kind": "clearance_box", "mean": float(min(model["mean"], np.quantile(mu, 1.0 - side))),
             "std_lower": float(min(model["std"], np.quantile(sd, 1.0 - side))),
             "std_upper": float(max(model["std"], np.quantile(sd, side))), "units": "m",
             "confidence": settings.confidence, "n_boot": settings.curve_bootstrap_samples}
    return {**model, "estimate": {k: model[k] for k in ("kind", "mean", "std", "units")}, "upper": upper}


def _spec_of(fit: Mapping) -> dict | None:
    if fit.get("kind") == "cdf":
        return _curve_spec(fit["family"], fit["params"])
    if fit.get("kind") == "trend":
        return _curve_spec("trend", fit)
    return None


def _refusal(spec: Mapping | None, slopes, where: str) -> str | None:
    """Why a QQ spec leaves the data's range (:func:`landsafe.stats.failure_curve.check_curve`), or None."""
    if spec is None or spec["kind"] == "table" or not len(slopes):
        return None
    family = "trend" if spec["kind"] == "trend" else spec["family"]
    try:
        check_curve(family, spec if family == "trend" else spec["params"], slopes, where)
    except CurveRejected as exc:
        return str(exc)
    return None


def _qq_specs(model: dict, records, mode: str, settings, group: str = "") -> dict:
    """``estimate`` (fit to the nominal points) and ``upper`` (fit to the 95 % points) of a QQ model.

    A fit outside the data's range is refused as in the MLE path: a refused 95 % fit turns the
    mode into the per-case bound model, a refused nominal fit leaves the per-case estimates.
    """
    if model.get("kind") == "none":
        return model
    main = _spec_of(model)
    other = model.get("alternative")
    if other is None and model.get("kind") == "trend":
        s, p = group_points(records, mode, "nominal" if model.get("bound") == "upper95" else "upper95")
        try:
            t = fit_trend(s, p, min_points=max(2, settings.min_fit_points))
            other = {"kind": "trend", "a": t.a, "b": t.b}
        except FitError:
            other = None
    alt = _spec_of(other) if other else None
    upper, nominal = (main, alt) if model.get("bound") == "upper95" else (alt, main)
    pts = _mode_points(records, mode)
    slopes = [q[0] for q in pts]
    where = f"group {group} mode {mode} (qq95)"
    why = _refusal(upper, slopes, where + " 95 % fit")
    if why:
        log.warning("%s -> per-case bound model", why)
        counts = {k: model[k] for k in ("n_exceedances", "n", "ess", "bound_only") if k in model}
        return {**_case_bounds(pts, counts, why + " -> per-case bound model"), "fit": "qq95"}
    refused_nominal = _refusal(nominal, slopes, where + " nominal fit")
    if nominal is None or model.get("bound_only") or refused_nominal:
        nominal = _table(slopes, [q[1] for q in pts])
    if upper is None:
        upper = _table(slopes, [q[2] for q in pts])
    out = {**model, "fit": "qq95", "estimate": nominal, "upper": upper}
    if refused_nominal:
        out["estimate_refused"] = refused_nominal
    return out


def _joint_model(group: str, records, touchdowns, settings) -> dict:
    """"Any failure" of the slope modes per touchdown, fitted as a trend, with the per-case check."""
    check = [[float(parse_case(r["case"]).slope_deg), float(r["joint"]["estimate"]), float(r["joint"]["product_of_modes"])]
             for r in records if r.get("joint", {}).get("status") == "ok"]
    if settings.curve_fit == "mle":
        model = _mle_mode(group, JOINT, ["trend"], records, touchdowns, settings)
    else:
        pts = _mode_points(records, JOINT)
        counts = {"n_exceedances": int(sum(r["joint"].get("n_exceeding", 0) for r in records if "joint" in r)),
                  "bound_only": False}
        counts["bound_only"] = counts["n_exceedances"] == 0
        model = _qq_specs(_trend_of([p[0] for p in pts], [p[2] for p in pts], "upper95", counts, settings)
                          if pts else {"kind": "none", "reason": "no joint counts in the case records"},
                          [{**r, "modes": {**r["modes"], JOINT: r.get("joint", {})}} for r in records], JOINT, settings,
                          group)
    return {**model, "modes": list(SLOPE_MODES), "check_joint_vs_product": check,
            "dependence": "none assumed: counted per touchdown over the slope modes"}


def build_failure_model(group: Mapping, records: Sequence[Mapping], clearance_record: Mapping | None = None,
                        settings: StatisticsConfig | Mapping | None = None,
                        touchdowns: Sequence[GroupTouchdowns] | None = None,
                        clearance_touchdowns: GroupTouchdowns | None = None) -> dict:
    """The failure-model record of a group (``results/failure_models/{group}.json``).

    Parameters
    ----------
    group, records
        The analysis group and its cases' statistics records (one per slope).
    clearance_record
        The record of the group's clearance case (8.2.3), or None.
    settings
        ``statistics`` section.
    touchdowns, clearance_touchdowns
        :func:`campaign_touchdowns` of the group's cases and of the clearance case; required by
        ``curve_fit: mle``.
    """
    from landsafe.campaigns.config import AnalysisGroup

    settings = typed(settings, StatisticsConfig)
    group = typed(group, AnalysisGroup).model_dump()
    name = group["name"]
    if settings.curve_fit == "mle":
        if touchdowns is None:
            raise ValueError(f"group {name}: statistics.curve_fit 'mle' fits the touchdowns; give the campaigns "
                             f"of its cases (or set curve_fit: qq95)")
        families = ["lognormal", "weibull"] if settings.instability_family == "best" else [settings.instability_family]
        modes = {"instability": _mle_mode(name, "instability", families, records, touchdowns, settings)}
        for mode in TREND_MODES:
            modes[mode] = _mle_mode(name, mode, ["trend"], records, touchdowns, settings)
    else:
        modes = {"instability": _qq_specs(_instability(records, settings), records, "instability", settings, name)}
        for mode in TREND_MODES:
            modes[mode] = _qq_specs(_trend(records, mode, settings), records, mode, settings, name)
    modes["ground_contact"] = _clearance_band(_clearance(clearance_record, clearance_case_of(group)),
                                              clearance_touchdowns, settings)
    out = {"group": name, "lander": group["lander"], "feature": group.get("feature", "F"),
           "soil": group.get("soil", "R"), "gravity": group.get("gravity", "L"),
           "cases": [r["case"] for r in records], "confidence": settings.confidence, "curve_fit": settings.curve_fit,
           "modes": modes}
    if records and all(r.get("joint", {}).get("status") == "ok" for r in records):
        out["joint"] = _joint_model(name, records, touchdowns, settings)
    return out
