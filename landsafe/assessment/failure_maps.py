"""Per-pixel failure maps from fitted failure models and terrain rasters (thesis 8.2, Fig. 8-9).

Each failure mode's map holds P_fail | land in pixel i on the DTM grid:

- ``instability``: the P_fail(slope) CDF (lognormal eq. 8.1, or Weibull) at S_ub (eq. 8.2), or,
  when no CDF could be fitted to the bounds (none unstable), their trend eq. 8.3 at S_ub;
- ``ground_contact``: eq. 8.7 with the flat-ground clearance N(mu_gc, sigma_gc^2) (eq. 8.4)
  and the roughness N(R, sigma_R^2) (eq. 8.5, 8.6);
- ``primary_stroke``, ``secondary_compression``: the trend eq. 8.3 at S_ub;
  ``secondary_tension``: the trend eq. 8.3 at S_lb.

Every map comes twice: the ``estimate`` and the 95 % ``upper`` bound, from the model's two specs
(``landsafe.stats.failure_models``; a model without them, e.g. written by hand, is both). A
``table`` spec (the bootstrap band, the per-case bound model) is interpolated linearly in slope
at both ends of the slope confidence interval (eq. 8.2) and the larger value is taken; a
``clearance_box`` spec (the ground-contact bound) is eq. 8.7 at the box corner that maximises it.

The composite map is the probability of *any* failure. The slope-driven modes (instability and
the three strokes) are measured on the same touchdowns, so their union is counted per touchdown
and fitted as its own curve (the failure model's ``joint``): no dependence among them is
assumed (:func:`joint_composite`). Ground contact comes from another case (the flat clearance
case) and depends on the roughness, not on the slope; it is combined with the joint slope
modes as independent given the pixel, 1 - (1 - P_joint)(1 - P_contact), and never below any
single mode's map (P(any) >= P(mode): a bound-only mode's zero-failure bound can exceed the joint
curve's extrapolation to low slopes). Where the slope modes
come from different groups (no joint curve), the composite falls back to the product rule
1 - prod_m (1 - P_m) over all modes, which assumes every mode independent given the pixel
(:func:`composite_map`; it over-states the composite when the modes share causes, e.g. steep
ground driving instability and primary stroke together, and stacks their floors). A pixel where
any modelled mode is NaN (terrain nodata) is NaN in the composite: nodata is never read as safe.

Failure-model JSON (results/failure_models/{group}.json): a mode is one
of ``{"kind": "cdf", "family": "lognormal"|"weibull", "params": {...}}``,
``{"kind": "trend", "a": .., "b": ..}``, ``{"kind": "clearance_normal", "mean": .., "std": ..}``
or ``{"kind": "none", "reason": ..}`` (not fitted -> an all-NaN map, i.e. unassessed). A model
with ``bound_only: true`` was fitted to zero-failure bounds (no exceedance observed): its map is
an upper bound of P_fail (``landsafe.stats.failure_models``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import numpy as np

from landsafe.assessment.contact import contact_probability
from landsafe.assessment.instability import (instability_probability, slope_confidence_bounds,
                                               weibull_instability_probability)
from landsafe.assessment.stroke import STROKE_MODES, stroke_probability_map, trend_probability_map

__all__ = [
    "MODES",
    "MODE_LABELS",
    "FIGURE_8_9_ORDER",
    "TerrainLayers",
    "fit_description",
    "load_failure_model",
    "failure_map",
    "failure_maps",
    "composite_map",
    "joint_composite",
    "load_joint_model",
    "classify",
    "ESTIMATES",
]

#: The two maps of every mode: the estimate and the 95 % upper bound (keys of a model's specs).
ESTIMATES = ("estimate", "upper")

#: Failure modes in the row order of Table 8-8.
MODES = ("instability", "ground_contact", "primary_stroke", "secondary_compression", "secondary_tension")

MODE_LABELS = {
    "instability": "Instability",
    "ground_contact": "Inadvertent ground contact",
    "primary_stroke": "Exceedance of primary strut stroke limit",
    "secondary_compression": "Exceedance of secondary strut stroke limit (compression)",
    "secondary_tension": "Exceedance of secondary strut stroke limit (tension)",
    "any": "Any failure (composite)",
}

#: Slope-driven modes: measured on the same touchdowns, their union is the joint curve.
SLOPE_MODES = ("instability", "primary_stroke", "secondary_compression", "secondary_tension")

#: Panel order of Fig. 8-9 (a)-(e); (f) is the composite.
FIGURE_8_9_ORDER = ("instability", "ground_contact", "secondary_tension", "secondary_compression",
                    "primary_stroke")

_KINDS = {
    "instability": {"cdf", "trend", "case_bounds"},
    "ground_contact": {"clearance_normal"},
    "primary_stroke": {"trend", "case_bounds"},
    "secondary_compression": {"trend", "case_bounds"},
    "secondary_tension": {"trend", "case_bounds"},
    "any": {"trend", "case_bounds"},
}
#: Kinds of the ``estimate`` / ``upper`` specs per mode.
_SPEC_KINDS = {mode: ({"clearance_normal", "clearance_box"} if mode == "ground_contact" else
                      {"cdf", "trend", "table"} if mode == "instability" else {"trend", "table"})
               for mode in _KINDS}


@dataclass(frozen=True)
class TerrainLayers:
    """The terrain rasters of one site on the DTM grid.

    slope_deg, slope_sigma_deg (deg), roughness_m, roughness_sigma_m (m), n_inliers (count, eta
    of eq. 8.2); NaN = nodata. All five must have the same shape.
    """

    slope_deg: np.ndarray
    slope_sigma_deg: np.ndarray
    roughness_m: np.ndarray
    roughness_sigma_m: np.ndarray
    n_inliers: np.ndarray

    def __post_init__(self) -> None:
        shapes = {name: np.shape(getattr(self, name)) for name in
                  ("slope_deg", "slope_sigma_deg", "roughness_m", "roughness_sigma_m", "n_inliers")}
        if len(set(shapes.values())) != 1:
            raise ValueError(f"terrain rasters differ in shape: {shapes}")

    @property
    def shape(self) -> tuple[int, ...]:
        return np.shape(self.slope_deg)


def _require(model: Mapping, key: str, where: str) -> float:
    if key not in model:
        raise ValueError(f"{where}: missing key {key!r}")
    value = float(model[key])
    if not np.isfinite(value):
        raise ValueError(f"{where}: {key} = {model[key]!r} is not finite")
    return value


def validate_mode_model(mode: str, model: Mapping, where: str = "failure model") -> None:
    """Raise ValueError naming the file/mode/key if ``model`` cannot drive ``mode``'s map."""
    where = f"{where}: mode {mode!r}"
    if mode not in _KINDS:
        raise ValueError(f"{where}: unknown failure mode; known: {list(MODES)}")
    kind = model.get("kind")
    if kind == "none":
        return
    if kind not in _KINDS[mode]:
        raise ValueError(f"{where}: kind {kind!r} cannot be mapped; expected one of "
                         f"{sorted(_KINDS[mode] | {'none'})}")
    if kind == "case_bounds" and not all(w in model for w in ESTIMATES):
        raise ValueError(f"{where}: a case_bounds model needs its 'estimate' and 'upper' tables")
    if kind == "cdf":
        family = model.get("family")
        params = model.get("params", {})
        if family == "lognormal":
            _require(params, "mu", where + " params")
            if _require(params, "sigma", where + " params") <= 0:
                raise ValueError(f"{where}: lognormal sigma must be > 0")
        elif family == "weibull":
            if _require(params, "k", where + " params") <= 0 or _require(params, "lambda", where + " params") <= 0:
                raise ValueError(f"{where}: Weibull k and lambda must be > 0")
        else:
            raise ValueError(f"{where}: family {family!r} unsupported; expected 'lognormal' or 'weibull'")
        if model.get("slope_unit", "deg") != "deg":
            raise ValueError(f"{where}: slope_unit {model.get('slope_unit')!r}; the fits are in deg")
    elif kind == "trend":
        if _require(model, "a", where) < 0:
            raise ValueError(f"{where}: trend a must be >= 0")
        _require(model, "b", where)
        if model.get("slope_unit", "deg") != "deg":
            raise ValueError(f"{where}: slope_unit {model.get('slope_unit')!r}; the fits are in deg")
    elif kind == "clearance_normal":
        _check_clearance(model, where, ("std",))
    for which in ESTIMATES:
        if which in model:
            _validate_spec(mode, model[which], f"{where} {which}")


def _check_clearance(spec: Mapping, where: str, stds) -> None:
    _require(spec, "mean", where)
    for key in stds:
        if _require(spec, key, where) < 0:
            raise ValueError(f"{where}: {key} must be >= 0")
    if spec.get("units", "m") != "m":
        raise ValueError(f"{where}: units {spec.get('units')!r}; expected 'm'")


def _validate_spec(mode: str, spec: Mapping, where: str) -> None:
    """An ``estimate`` / ``upper`` spec (module doc)."""
    kind = spec.get("kind") if isinstance(spec, Mapping) else None
    if kind not in _SPEC_KINDS[mode]:
        raise ValueError(f"{where}: kind {kind!r} cannot be mapped; expected one of {sorted(_SPEC_KINDS[mode])}")
    if kind == "table":
        s, p = np.asarray(spec.get("slope_deg", []), float), np.asarray(spec.get("p", []), float)
        if s.ndim != 1 or s.size == 0 or s.shape != p.shape:
            raise ValueError(f"{where}: table needs slope_deg and p of one non-zero length")
        if np.any(np.diff(s) < 0) or not np.all(np.isfinite(s)):
            raise ValueError(f"{where}: table slope_deg must be finite and increasing")
        if not np.all((p >= 0) & (p <= 1)):
            raise ValueError(f"{where}: table p must lie in [0, 1]")
    elif kind == "clearance_box":
        _check_clearance(spec, where, ("std_lower", "std_upper"))
    elif kind == "clearance_normal":
        _check_clearance(spec, where, ("std",))
    else:
        validate_mode_model("instability" if kind == "cdf" else "primary_stroke", spec, where)


def fit_description(model: Mapping) -> str:
    """What a mode's map was fitted from, for titles and tables: kind, bound and sample size."""
    kind = model.get("kind")
    if kind == "none":
        return "unassessed: no failure model"
    size = ""
    if model.get("n"):
        size = f", N = {int(model['n'])}" + (f" (ESS {float(model['ess']):.0f})" if model.get("ess") else "")
    if kind == "clearance_normal":
        band = "; bound: bootstrap box" if model.get("upper", {}).get("kind") == "clearance_box" else ""
        return f"normal clearance fit of {model.get('case', 'the flat case')}{size}{band}"
    if kind == "case_bounds":
        why = ("no exceedance observed" if model.get("bound_only")
               else f"fit refused: {model.get('fit_rejected', '')}")
        return f"per-case bound model ({why}){size}"
    what = f"{model.get('family', '')} fit" if kind == "cdf" else "trend a e^(bS)"
    if model.get("fit") == "mle":
        return (f"{what} by weighted MLE over the touchdowns, bootstrap 95 % band, "
                f"{model.get('n_exceedances', '?')} exceedances{size}")
    if model.get("fit") == "qq95":
        return f"{what} by QQ regression (estimate: nominal points, bound: 95 % points){size}"
    if model.get("bound_only"):
        return f"bound only: {what} to zero-failure bounds, no exceedance observed{size}"
    return f"{what} to {model.get('bound', 'upper95')} points, {model.get('n_exceedances', '?')} exceedances{size}"


def _read_model_file(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"cannot read failure model {path}: {exc}") from exc


def load_failure_model(path: str | Path, mode: str) -> dict:
    """Read mode ``mode`` of a failure-model JSON and validate it."""
    path = Path(path)
    doc = _read_model_file(path)
    modes = doc.get("modes")
    if not isinstance(modes, dict) or mode not in modes:
        raise ValueError(f"failure model {path}: no mode {mode!r} (has {sorted(modes or {})})")
    model = dict(modes[mode])
    validate_mode_model(mode, model, where=f"failure model {path}")
    model.setdefault("group", doc.get("group"))
    model.setdefault("lander", doc.get("lander"))
    return model


def _spec(model: Mapping, which: str) -> Mapping:
    if which not in ESTIMATES:
        raise ValueError(f"which must be one of {ESTIMATES}, got {which!r}")
    return model.get(which, model)  # a model without specs (hand-written, older files) is both


def _table_map(spec: Mapping, terrain: TerrainLayers, confidence: float) -> np.ndarray:
    """A tabulated P(S) at both ends of the slope interval (eq. 8.2), the larger one."""
    lower, upper = slope_confidence_bounds(terrain.slope_deg, terrain.slope_sigma_deg, terrain.n_inliers, confidence)
    s, p = np.asarray(spec["slope_deg"], float), np.asarray(spec["p"], float)
    out = np.maximum(np.interp(np.nan_to_num(lower), s, p), np.interp(np.nan_to_num(upper), s, p))
    return np.where(np.isfinite(lower) & np.isfinite(upper), out, np.nan)


def failure_map(mode: str, model: Mapping, terrain: TerrainLayers, confidence: float = 0.95,
                which: str = "estimate") -> np.ndarray:
    """P_fail | land in pixel for one failure mode on the DTM grid (float64, NaN = unassessed).

    ``which``: ``estimate`` or ``upper`` (the 95 % bound), the model's spec of that name.
    """
    validate_mode_model(mode, model)
    if model["kind"] == "none":
        return np.full(terrain.shape, np.nan)
    spec = _spec(model, which)
    kind = spec["kind"]
    if kind == "table":
        out = _table_map(spec, terrain, confidence)
    elif kind == "clearance_box":
        out = np.maximum(*(contact_probability(terrain.roughness_m, terrain.roughness_sigma_m, float(spec["mean"]),
                                               float(spec[k])) for k in ("std_lower", "std_upper")))
    elif kind == "trend" and mode in ("instability", "any"):
        out = trend_probability_map(terrain.slope_deg, terrain.slope_sigma_deg, terrain.n_inliers,
                                    float(spec["a"]), float(spec["b"]), confidence)
    elif mode == "instability":
        p = spec["params"]
        if spec["family"] == "lognormal":
            out = instability_probability(terrain.slope_deg, terrain.slope_sigma_deg, terrain.n_inliers,
                                          float(p["mu"]), float(p["sigma"]), confidence)
        else:
            out = weibull_instability_probability(terrain.slope_deg, terrain.slope_sigma_deg, terrain.n_inliers,
                                                  float(p["k"]), float(p["lambda"]), confidence)
    elif mode == "ground_contact":
        out = contact_probability(terrain.roughness_m, terrain.roughness_sigma_m,
                                  float(spec["mean"]), float(spec["std"]))
    else:
        assert mode in STROKE_MODES
        out = stroke_probability_map(mode, terrain.slope_deg, terrain.slope_sigma_deg, terrain.n_inliers,
                                     float(spec["a"]), float(spec["b"]), confidence)
    return np.asarray(out, dtype=float)


def failure_maps(models: Mapping[str, Mapping], terrain: TerrainLayers,
                 confidence: float = 0.95, which: str = "estimate") -> dict[str, np.ndarray]:
    """Maps of every mode in :data:`MODES` (``models`` must hold all five)."""
    missing = [m for m in MODES if m not in models]
    if missing:
        raise ValueError(f"failure models missing for modes {missing}")
    return {mode: failure_map(mode, models[mode], terrain, confidence, which) for mode in MODES}


def composite_map(maps: Mapping[str, np.ndarray], modelled: list[str] | None = None) -> np.ndarray:
    """The product rule 1 - prod (1 - P_m): every mode independent given the pixel (module doc).

    ``modelled`` = the modes that have a fitted model (default: all in ``maps``); a pixel where
    any of them is NaN is NaN.
    """
    modes = list(maps) if modelled is None else list(modelled)
    if not modes:
        raise ValueError("composite of no failure mode")
    survive = np.ones(np.shape(maps[modes[0]]))
    for m in modes:
        survive = survive * (1.0 - np.asarray(maps[m], dtype=float))
    return 1.0 - survive


def joint_composite(joint_map: np.ndarray, contact_map: np.ndarray | None) -> np.ndarray:
    """Any failure: the joint slope-mode map (counted per touchdown) and ground contact, the latter
    independent given the pixel (another case; roughness, not slope): 1 - (1 - P_joint)(1 - P_contact).
    ``contact_map`` None (unfitted) leaves the joint map alone."""
    joint = np.asarray(joint_map, dtype=float)
    if contact_map is None:
        return joint.copy()
    return 1.0 - (1.0 - joint) * (1.0 - np.asarray(contact_map, dtype=float))


def load_joint_model(path: str | Path) -> dict | None:
    """The ``joint`` ("any slope-mode failure") model of a failure-model JSON, validated; None if absent."""
    path = Path(path)
    doc = _read_model_file(path)
    joint = doc.get("joint")
    if joint is None:
        return None
    model = dict(joint)
    validate_mode_model("any", model, where=f"failure model {path} joint")
    model.setdefault("group", doc.get("group"))
    return model


def classify(p_fail: np.ndarray, thresholds) -> np.ndarray:
    """Classes of Fig. 8-9 as uint8: 0 = no data, k = 1 + number of thresholds exceeded.

    With the thesis's thresholds (0.005, 0.010): 1 = P <= 0.005, 2 = P <= 0.010, 3 = P > 0.010.
    """
    th = np.asarray(thresholds, dtype=float)
    if th.ndim != 1 or th.size == 0 or np.any(np.diff(th) <= 0):
        raise ValueError(f"class thresholds must be a strictly increasing list, got {list(th)}")
    p = np.asarray(p_fail, dtype=float)
    classes = 1 + np.searchsorted(th, np.where(np.isnan(p), 0.0, p), side="left")
    return np.where(np.isnan(p), 0, classes).astype(np.uint8)
