"""P_fail(slope) fitted by weighted maximum likelihood to the touchdowns of a group (6.3.2, 6.4, 8.2).

Each touchdown i of the slope case k (slope S_k, deg) is a Bernoulli trial y_ki (1 = the mode
failed) carrying its importance weight w_ki (eq. 6.17; p / q of the proposal). The curve
P(S; theta) maximises the weighted log-likelihood

    l(theta) = sum_k sum_i w~_ki [y_ki ln P(S_k) + (1 - y_ki) ln(1 - P(S_k))],
    w~_ki = N_k w_ki / sum_i w_ki          (each case's weights normalised to its N_k),

which depends on the touchdowns only through the weighted failure fraction of each case,
p_k = sum_i w_ki y_ki / sum_i w_ki (eq. 6.9 at the limit): l = sum_k N_k [p_k ln P_k +
(1 - p_k) ln(1 - P_k)]. Every case term is an unbiased estimating equation for P(S_k), so the
estimate is consistent whatever the per-case constant; N_k makes it the ordinary Bernoulli
maximum likelihood when all weights are 1, and weighs equal cases equally. The constant does
not carry the precision: the 95 % band is a deterministic bootstrap (touchdowns resampled with
replacement within each case, fixed seed, the whole fit repeated), which sees the real spread of
the weights instead of an effective size (Kish's ESS understates the information on tail events,
issue 22). The band is the pointwise one-sided ``confidence`` quantile of the bootstrap curves,
tabulated on :data:`BAND_SLOPES_DEG`.

Families (P in [0, 1], S in deg):

* ``lognormal`` (eq. 8.1, 6.19): P = Phi((ln S - mu) / sigma), fitted as the probit
  Phi(alpha + beta ln S) (concave log-likelihood), sigma = 1/beta, mu = -alpha/beta;
* ``weibull`` (eq. 6.20): P = 1 - exp(-(S / lambda)^k), the complementary log-log link;
* ``trend`` (eq. 6.21, 8.3): P = min(a e^(b S), P_CAP), capped below 1 (the log link).

A fit whose parameters leave the data's range is refused (:class:`CurveRejected`, naming the
group and mode): a lognormal median beyond :data:`MAX_MEDIAN_FACTOR` times the largest tested
slope or sigma above :data:`MAX_LOG_SIGMA` (the LEM B05 sigma 26 of README is such a fit), a
trend steeper than :data:`MAX_TREND_RATE` per deg or reaching the cap inside the tested slopes,
or no increase with slope for the CDF families.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass, field
from typing import Literal, Sequence

import numpy as np
from scipy import optimize, special

__all__ = ["BAND_SLOPES_DEG", "CaseFailures", "CurveFit", "CurveRejected", "check_curve", "FAMILIES", "MAX_LOG_SIGMA",
           "MAX_MEDIAN_FACTOR", "MAX_TREND_RATE", "P_CAP", "case_rates", "curve_value", "fit_failure_curve"]

FAMILIES = ("lognormal", "weibull", "trend")
#: Cap of the exponential trend (eq. 6.21 grows without bound; a probability cannot).
P_CAP = 1.0 - 1e-9
#: Refusal limits (module doc): median <= 3 x the largest tested slope; sigma <= 2 (the CDF's 5-95 %
#: span would exceed a factor e^(2 * 3.29) = 720 in slope, far beyond any group's tested range).
MAX_MEDIAN_FACTOR = 3.0
MAX_LOG_SIGMA = 2.0
#: A trend rate above 0.5 /deg multiplies P by e^5 = 148 over 10 deg: a step, not a trend.
MAX_TREND_RATE = 0.5
#: Slopes (deg) on which the bootstrap band is tabulated; maps interpolate linearly.
BAND_SLOPES_DEG = np.linspace(0.0, 90.0, 361)
_TINY = 1e-300


class CurveRejected(ValueError):
    """A fitted P_fail(slope) whose parameters leave the data's range (module doc)."""


@dataclass(frozen=True)
class CaseFailures:
    """The touchdowns of one slope case for one failure mode.

    ``slope_deg``: the case's slope (deg); ``weights``: importance weights (any scale, >= 0);
    ``failed``: bool per touchdown; ``case``: case id for messages.
    """

    slope_deg: float
    weights: np.ndarray
    failed: np.ndarray
    case: str = ""

    def __post_init__(self) -> None:
        w, y = np.asarray(self.weights, float), np.asarray(self.failed, bool)
        if w.shape != y.shape or w.ndim != 1 or w.size == 0:
            raise ValueError(f"case {self.case!r}: weights {w.shape} and failures {y.shape} must be 1-D of one length")
        if not np.all(np.isfinite(w)) or np.any(w < 0) or not w.sum() > 0:
            raise ValueError(f"case {self.case!r}: weights must be finite, >= 0 and not all zero")
        object.__setattr__(self, "weights", w)
        object.__setattr__(self, "failed", y)

    @property
    def n(self) -> int:
        return int(self.weights.size)

    @property
    def rate(self) -> float:
        """Weighted failure fraction p_k (eq. 6.9 at the limit)."""
        return float(np.sum(self.weights[self.failed]) / np.sum(self.weights))


def case_rates(cases: Sequence[CaseFailures]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(slopes in deg, weighted failure fractions p_k, touchdown counts N_k) of the cases."""
    return (np.array([c.slope_deg for c in cases], float), np.array([c.rate for c in cases], float),
            np.array([c.n for c in cases], float))


def _eta(family: str, theta: np.ndarray, s: np.ndarray) -> np.ndarray:
    x = np.log(np.maximum(s, _TINY)) if family in ("lognormal", "weibull") else s
    return theta[0] + theta[1] * x


def _log_p_q(family: str, eta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ln P and ln(1 - P) for the family's link."""
    if family == "lognormal":
        return special.log_ndtr(eta), special.log_ndtr(-eta)
    if family == "weibull":  # P = 1 - exp(-e^eta)
        e = np.exp(np.minimum(eta, 700.0))
        return np.log(np.maximum(-np.expm1(-e), _TINY)), -e
    lp = np.minimum(eta, np.log(P_CAP))
    return lp, np.log1p(-np.exp(lp))


def curve_value(family: str, theta, slope_deg) -> np.ndarray:
    """P(S) of a family at link parameters ``theta`` (alpha, beta); 0 at S <= 0 for the CDFs."""
    s = np.asarray(slope_deg, float)
    lp, _ = _log_p_q(family, _eta(family, np.asarray(theta, float), s))
    p = np.exp(lp)
    return np.where((s <= 0) & (family != "trend"), 0.0, p)


def _dlog_p_q(family: str, eta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """d ln P / d eta and d ln(1 - P) / d eta (the score of the link)."""
    if family == "lognormal":
        log_phi = -0.5 * eta * eta - 0.5 * np.log(2.0 * np.pi)
        return np.exp(log_phi - special.log_ndtr(eta)), -np.exp(log_phi - special.log_ndtr(-eta))
    if family == "weibull":
        e = np.exp(np.minimum(eta, 700.0))
        return e / np.maximum(np.expm1(e), _TINY), -e
    capped = eta >= np.log(P_CAP)
    pp = np.exp(np.minimum(eta, np.log(P_CAP)))
    return np.where(capped, 0.0, 1.0), np.where(capped, 0.0, -pp / (1.0 - pp))


def _negloglik(theta, family, s, p, n):
    eta = _eta(family, theta, s)
    lp, lq = _log_p_q(family, eta)
    dp, dq = _dlog_p_q(family, eta)
    g = -n * (p * dp + (1.0 - p) * dq)
    x = np.log(np.maximum(s, _TINY)) if family in ("lognormal", "weibull") else s
    return -float(np.sum(n * (p * lp + (1.0 - p) * lq))), np.array([np.sum(g), np.sum(g * x)])


def _start(family: str, s, p, n) -> np.ndarray:
    """Least-squares line through the linearised, slightly shrunk rates (the start of the search)."""
    q = (p * n + 0.5) / (n + 1.0)
    if family == "lognormal":
        x, z = np.log(s), special.ndtri(q)
    elif family == "weibull":
        x, z = np.log(s), np.log(-np.log1p(-q))
    else:
        x, z = s, np.log(q)
    b, a = np.polyfit(x, z, 1) if np.ptp(x) > 0 else (0.0, float(np.mean(z)))
    return np.array([a, b])


def _maximise(family, s, p, n, start=None) -> tuple[np.ndarray, float, bool]:
    x0 = _start(family, s, p, n) if start is None else start
    res = optimize.minimize(_negloglik, x0, args=(family, s, p, n), jac=True, method="BFGS",
                            options={"gtol": 1e-9 * float(np.sum(n)), "maxiter": 2000})
    if not res.success:  # a flat or kinked likelihood (e.g. the trend at its cap): the simplex copes
        res = optimize.minimize(lambda th: _negloglik(th, family, s, p, n)[0], res.x, method="Nelder-Mead",
                                options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 20000, "maxfev": 40000})
    return np.asarray(res.x, float), float(-res.fun), bool(res.success)


def _named(family: str, theta: np.ndarray) -> dict:
    alpha, beta = float(theta[0]), float(theta[1])
    if family == "trend":
        return {"a": float(np.exp(alpha)), "b": beta}
    if beta <= 0:
        return {"beta": beta, "alpha": alpha}
    if family == "lognormal":
        return {"mu": -alpha / beta, "sigma": 1.0 / beta, "median": float(np.exp(-alpha / beta))}
    return {"k": beta, "lambda": float(np.exp(-alpha / beta))}


def check_curve(family: str, params: dict, slopes, where: str) -> None:
    """Raise :class:`CurveRejected` when a curve's parameters leave the data's range (module doc).

    ``params``: ``{"a", "b"}`` (trend), ``{"mu", "sigma", ...}`` (lognormal), ``{"k", "lambda", ...}``
    (Weibull), as :attr:`CurveFit.params` or a QQ fit names them; ``slopes``: the tested slopes (deg).
    Any fit method goes through it (``statistics.curve_fit`` mle and qq95).
    """
    s = np.asarray(slopes, float)
    s_max = float(np.max(s))
    if family == "trend":
        a, b = float(params["a"]), float(params["b"])
        if abs(b) > MAX_TREND_RATE:
            raise CurveRejected(f"{where}: trend a e^(bS) fitted with b = {b:.3g} /deg, steeper than "
                                f"{MAX_TREND_RATE} /deg: a step, not a trend")
        if float(np.max(a * np.exp(b * s))) >= P_CAP:
            raise CurveRejected(f"{where}: trend a e^(bS) reaches 1 inside the tested slopes")
        return
    if "beta" in params:
        raise CurveRejected(f"{where}: {family} P_fail(slope) does not increase with slope "
                            f"(link slope {params['beta']:.3g})")
    if family == "lognormal":
        if params["sigma"] > MAX_LOG_SIGMA or params["median"] > MAX_MEDIAN_FACTOR * s_max:
            raise CurveRejected(f"{where}: lognormal fit leaves the data's range: median {params['median']:.3g} deg "
                                f"(limit {MAX_MEDIAN_FACTOR:g} x the largest slope {s_max:g} deg), sigma "
                                f"{params['sigma']:.3g} (limit {MAX_LOG_SIGMA:g})")
    elif params["lambda"] > MAX_MEDIAN_FACTOR * s_max or 1.0 / params["k"] > MAX_LOG_SIGMA:
        raise CurveRejected(f"{where}: Weibull fit leaves the data's range: scale {params['lambda']:.3g} deg "
                            f"(limit {MAX_MEDIAN_FACTOR:g} x the largest slope {s_max:g} deg), shape "
                            f"{params['k']:.3g} (1/shape limit {MAX_LOG_SIGMA:g})")


@dataclass(frozen=True)
class CurveFit:
    """A maximum-likelihood P_fail(slope) with its bootstrap band (module doc)."""

    family: str
    theta: np.ndarray
    loglik: float
    slopes: np.ndarray
    rates: np.ndarray
    n: np.ndarray
    band_upper: np.ndarray
    n_boot: int
    seed: int
    confidence: float
    band_slopes: np.ndarray = field(default_factory=lambda: BAND_SLOPES_DEG.copy())

    @property
    def params(self) -> dict:
        return _named(self.family, self.theta)

    def __call__(self, slope_deg) -> np.ndarray:
        return curve_value(self.family, self.theta, slope_deg)

    def upper(self, slope_deg) -> np.ndarray:
        """The pointwise ``confidence`` bootstrap bound at ``slope_deg`` (linear in the table)."""
        return np.interp(np.asarray(slope_deg, float), self.band_slopes, self.band_upper)

    def to_dict(self) -> dict:
        return {"params": self.params, "loglik": self.loglik,
                "cases": [[float(s), float(p), int(n)] for s, p, n in zip(self.slopes, self.rates, self.n)],
                "upper_band": {"slope_deg": self.band_slopes.tolist(), "p": self.band_upper.tolist(),
                               "confidence": self.confidence, "method": "bootstrap within cases",
                               "n_boot": self.n_boot, "seed": self.seed}}


def _seed(seed: int, where: str) -> np.random.SeedSequence:
    return np.random.SeedSequence([int(seed), zlib.crc32(where.encode())])


def fit_failure_curve(cases: Sequence[CaseFailures], family: Literal["lognormal", "weibull", "trend"],
                      confidence: float = 0.95, n_boot: int = 400, seed: int = 0, where: str = "curve",
                      min_cases: int = 2) -> CurveFit:
    """Weighted maximum-likelihood P_fail(slope) over the touchdowns of ``cases`` (module doc).

    Parameters
    ----------
    cases
        One :class:`CaseFailures` per slope case of the group.
    family
        ``lognormal`` (eq. 8.1), ``weibull`` (eq. 6.20) or ``trend`` (eq. 6.21).
    confidence
        One-sided level of the pointwise bootstrap band.
    n_boot, seed
        Bootstrap resamples and seed (the stream also depends on ``where``, so modes differ).
    where
        "group ... mode ..." for the messages.
    min_cases
        Fewest distinct slopes.

    Returns
    -------
    CurveFit

    Raises
    ------
    CurveRejected
        No failure at all, too few slopes, or parameters outside the data's range.
    """
    if family not in FAMILIES:
        raise ValueError(f"{where}: family must be one of {FAMILIES}, got {family!r}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"{where}: confidence must lie in (0, 1), got {confidence!r}")
    if int(n_boot) < 20:
        raise ValueError(f"{where}: n_boot must be >= 20, got {n_boot!r}")
    s, p, n = case_rates(cases)
    if family != "trend" and np.any(s <= 0):
        # a CDF of the slope is 0 at 0 deg: a flat case without failure carries no information on
        # it (its likelihood term is 0) and is left out; a failure there cannot be fitted at all
        if np.any(p[s <= 0] > 0):
            raise CurveRejected(f"{where}: failures at {s.min():g} deg, where a {family} CDF of the slope is 0")
        cases = [c for c in cases if c.slope_deg > 0]
        s, p, n = case_rates(cases) if cases else (np.empty(0), np.empty(0), np.empty(0))
    if np.unique(s).size < max(2, min_cases):
        raise CurveRejected(f"{where}: a P_fail(slope) fit needs >= {max(2, min_cases)} distinct slopes "
                            f"(got {np.unique(s).size})")
    if not np.any(p > 0):
        raise CurveRejected(f"{where}: no failure observed in any case")
    theta, loglik, ok = _maximise(family, s, p, n)
    if not ok:
        raise CurveRejected(f"{where}: the {family} likelihood has no finite maximum (the search did not converge)")
    check_curve(family, _named(family, theta), s, where)
    rng = np.random.default_rng(_seed(seed, where))
    curves = np.empty((int(n_boot), BAND_SLOPES_DEG.size))
    for b in range(int(n_boot)):
        pb = np.empty(len(cases))
        for k, c in enumerate(cases):
            idx = rng.integers(0, c.n, c.n)
            w = c.weights[idx]
            pb[k] = float(np.sum(w[c.failed[idx]]) / w.sum()) if w.sum() > 0 else 0.0
        # a resample without failure has P = 0 everywhere (its likelihood grows towards it)
        curves[b] = 0.0 if not np.any(pb > 0) else curve_value(family, _maximise(family, s, pb, n, theta)[0],
                                                               BAND_SLOPES_DEG)
    band = np.maximum(np.quantile(curves, confidence, axis=0), curve_value(family, theta, BAND_SLOPES_DEG))
    return CurveFit(family, theta, loglik, s, p, n, np.minimum(band, 1.0), int(n_boot), int(seed), float(confidence))
