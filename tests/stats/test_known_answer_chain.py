"""Known answers through the glue: case_statistics -> failure_models -> failure_maps -> safety.

A toy campaign whose every failure probability is known in closed form. The conditions are
sampled uniformly (6.2.1, the real sampling shell) and weighted with the GNC laws of Table 6-1
(eq. 6.17). For a condition X with truncated GNC CDF F_X, F_X(X) is uniform under the weighted
law, so a measure built as

    y = L (1 + p(S) - F_X(X))         fails (y >= L, side "above") with probability p(S),
    d = F_X(X) - G(S)                  fails (d <= 0, side "below") with probability G(S),

exactly. The laws (slope S in deg): instability G = lognormal(median 20 deg, sigma 0.7) via v_v
(normal); primary stroke 0.10 e^{0.05 S} via the azimuth (uniform); secondary compression
0.08 e^{0.06 S} via the roll (uniform); secondary tension 0.5 e^{-0.04 S} via v_h (Rayleigh);
clearance N(0.5 m, 0.39 m) via the pitch (normal), independent of S. All probabilities lie in
9-60 %, where the Wald bound of eq. 6.10 and an exact binomial bound agree within a fraction
of the standard error, so the bound checks hold for either form.

Statistical tolerance: 4 standard errors sqrt(p (1 - p) / ESS) of a weighted proportion (ESS
is Kish's effective sample size, ~ 0.1 N here). The seed is fixed, so the test is deterministic.
"""

from __future__ import annotations

import math
from pathlib import Path
from statistics import NormalDist

import numpy as np
import pytest
from affine import Affine
from scipy import stats

from landsafe.assessment.failure_maps import MODES, TerrainLayers, composite_map, failure_map, failure_maps
from landsafe.assessment.safety import aggregate_to_cells, landing_safety
from landsafe.campaigns.aggregate import aggregate_shards
from landsafe.campaigns.config import SamplingConfig
from landsafe.campaigns.sampling import ranges_si, sample_conditions
from landsafe.campaigns.shards import SampleResult, run_shard
from landsafe.lander import load_lander_spec
from landsafe.stats.case_statistics import FAILURE_MODES, case_statistics, lander_limits
from landsafe.stats.failure_models import build_failure_model, campaign_touchdowns

RANGES = ranges_si(SamplingConfig(proposal="shell").ranges)  # the thesis's shell, Table 6-1 box
SPEC = load_lander_spec(Path(__file__).resolve().parents[2] / "config" / "landers" / "rll.yaml")
LIMITS = lander_limits(SPEC)
SLOPES = (8, 12, 16, 20, 24)
N = 6000
MEASURE_ATTRS = {k: ("m", k) for k in ("stability_distance", "ground_clearance", "primary_stroke",
                                       "secondary_tension", "secondary_compression")}

# --- the toy's laws ---------------------------------------------------------------------------
MU_L, SIGMA_L = math.log(20.0), 0.7
TRENDS = {"primary_stroke": (0.10, 0.05), "secondary_compression": (0.08, 0.06), "secondary_tension": (0.5, -0.04)}
MU_GC, SIGMA_GC = 0.50, 0.39


def p_instability(s):
    return stats.norm.cdf((np.log(s) - MU_L) / SIGMA_L)


def p_trend(mode, s):
    a, b = TRENDS[mode]
    return a * np.exp(b * np.asarray(s, float))


def p_true(mode, s):
    if mode == "instability":
        return float(p_instability(s))
    if mode == "ground_contact":
        return float(stats.norm.cdf(-MU_GC / SIGMA_GC))
    return float(p_trend(mode, s))


# Truncated GNC CDFs of Table 6-1 (written out here, independently of landsafe.stats.weights).
def _trunc(cdf, lo, hi):
    return lambda x: (cdf(x) - cdf(lo)) / (cdf(hi) - cdf(lo))


def _normal_cdf(mean, sd):
    return lambda x: 0.5 * math.erfc(-(x - mean) / (sd * math.sqrt(2.0)))


F = {
    "v_vertical": _trunc(_normal_cdf(2.0, 1.0 / 3.0), *RANGES["v_vertical"]),             # N(2.0, 3 sigma 1.0)
    "v_horizontal": _trunc(lambda x: 1.0 - math.exp(-x * x / (2.0 / 9.0)), *RANGES["v_horizontal"]),  # Rayleigh 1/3
    "azimuth": _trunc(lambda x: (x + math.pi) / (2.0 * math.pi), *RANGES["azimuth"]),      # U(-180, 180) deg
    "roll": _trunc(lambda x: (x + math.pi) / (2.0 * math.pi), *RANGES["roll"]),
    "pitch": _trunc(_normal_cdf(0.0, math.radians(5.0) / 3.0), *RANGES["pitch"]),          # N(0, 3 sigma 5 deg)
}
_STD_NORMAL = NormalDist()


def toy_case(slope_deg: int, n: int = N):
    s = float(slope_deg)
    p = {mode: p_true(mode, s) for mode in FAILURE_MODES}

    def simulate(c):
        u = {k: f(c[k]) for k, f in F.items()}
        z = _STD_NORMAL.inv_cdf(min(max(u["pitch"], 1e-12), 1.0 - 1e-12))
        return SampleResult("stable", "", {
            "stability_distance": u["v_vertical"] - p["instability"],
            "ground_clearance": MU_GC + SIGMA_GC * z,
            "primary_stroke": LIMITS["primary_stroke"] * (1 + p["primary_stroke"] - u["azimuth"]),
            "secondary_compression": LIMITS["secondary_compression"] * (1 + p["secondary_compression"] - u["roll"]),
            "secondary_tension": LIMITS["secondary_tension"] * (1 + p["secondary_tension"] - u["v_horizontal"]),
        })

    case = f"RLL-S{slope_deg:02d}-F-R-L"
    idx = list(range(n))
    ds = aggregate_shards([run_shard(sample_conditions(11, case, idx, RANGES), idx, simulate, MEASURE_ATTRS)],
                          n, RANGES)
    ds.attrs["case_id"] = case
    return ds


GROUP = {"name": "RLL-F-R-L", "lander": "RLL", "feature": "F", "soil": "R", "gravity": "L",
         "slopes_deg": list(SLOPES)}


#: The thesis's practice (QQ regression on the per-case points); MLE: the touchdowns (stage 2b).
QQ = {"curve_fit": "qq95"}
MLE = {"curve_fit": "mle", "curve_bootstrap_samples": 100}


@pytest.fixture(scope="module")
def campaigns():
    return [toy_case(s) for s in SLOPES]


@pytest.fixture(scope="module")
def records(campaigns):
    return [case_statistics(ds, LIMITS) for ds in campaigns]


@pytest.fixture(scope="module")
def mle_model(campaigns, records):
    touchdowns = [campaign_touchdowns(ds, rec) for ds, rec in zip(campaigns, records)]
    return build_failure_model(GROUP, records, records[0], MLE, touchdowns, touchdowns[0])


def _se(p, ess):
    return math.sqrt(p * (1.0 - p) / ess)


# --- stage 0: the failure-mode table and the lander's limits ----------------------------------
def test_failure_modes_sides_and_lander_limits():
    assert FAILURE_MODES == {
        "instability": ("stability_distance", "below"),          # d_stab <= 0, eq. 6.12
        "ground_contact": ("ground_clearance", "below"),         # d_gc <= 0, eq. 6.13
        "primary_stroke": ("primary_stroke", "above"),           # s >= limit, eq. 6.14
        "secondary_tension": ("secondary_tension", "above"),     # eq. 6.15
        "secondary_compression": ("secondary_compression", "above"),  # eq. 6.16
    }
    # RLL limits of Table 8-2 (config/landers/rll.yaml), each under its own mode
    assert lander_limits(SPEC) == LIMITS == {"instability": 0.0, "ground_contact": 0.0, "primary_stroke": 0.280,
                      "secondary_tension": 0.050, "secondary_compression": 0.140}


# --- stage 1: per-case statistics ---------------------------------------------------------------
def test_case_estimates_match_the_closed_form(records):
    for rec, s in zip(records, SLOPES):
        for mode, (measure, side) in FAILURE_MODES.items():
            m = rec["modes"][mode]
            assert m["status"] == "ok" and m["measure"] == measure
            assert m["side"] == side and m["limit"] == LIMITS[mode], mode
            p = p_true(mode, s)
            assert 0.09 < p < 0.61  # many exceedances: the regime where both bound forms agree
            assert m["n"] == N and 0.05 * N < m["ess"] < 0.5 * N
            assert m["estimate"] == pytest.approx(p, abs=4 * _se(p, m["ess"])), (mode, s)


def test_case_upper_bounds_are_the_95_percent_bounds(records):
    """Clopper-Pearson at 0.95 on the event's own effective size n* (Korn-Graubard), plus the GNC
    mass outside Table 6-1's box (0.81 %)."""
    for rec, s in zip(records, SLOPES):
        out = rec["gnc_mass_outside_box"]
        assert out == pytest.approx(1.0 - 0.9919, abs=5e-4)
        for mode in FAILURE_MODES:
            m = rec["modes"][mode]
            n_b = m["n_star"]
            assert m["bound_basis"] == "event" and m["bound_rule"] == "clopper_pearson_event"
            assert 0.0 < n_b <= m["n"] and m["bound_sample_size"] == n_b
            k = m["estimate"] * n_b
            assert m["upper_bound_in_box"] == pytest.approx(stats.beta.ppf(0.95, k + 1.0, n_b - k), rel=1e-9)
            assert m["upper_bound"] == pytest.approx(m["upper_bound_in_box"] + out, rel=1e-12)
            t = stats.t.ppf(0.95, n_b - 1.0)
            p = p_true(mode, s)
            closed = p + t * _se(p, n_b)
            assert m["upper_bound_in_box"] == pytest.approx(closed, abs=4 * _se(p, n_b)), (mode, s)
            # the bound lies about one-sided t-quantile standard errors above the estimate
            half = m["upper_bound_in_box"] - m["estimate"]
            wald = t * _se(m["estimate"], n_b)
            assert 0.95 * wald <= half <= 1.3 * wald, (mode, s)


def test_weighted_estimate_is_not_the_unweighted_fraction(records):
    """The GNC weights matter: tension fails on slow v_h, which the Rayleigh law favours."""
    m = records[0]["modes"]["secondary_tension"]
    p = p_true("secondary_tension", SLOPES[0])
    # uniform v_h on [0, 1.5] puts less mass below the Rayleigh quantile than the law does
    assert m["unweighted_estimate"] < p - 4 * _se(p, m["n"])


def test_ground_clearance_distribution_is_the_toy_normal(records):
    cand = records[0]["distributions"]["ground_clearance"]["candidates"]["normal"]
    se_mu = SIGMA_GC / math.sqrt(records[0]["ess"])
    assert cand["params"]["mu"] == pytest.approx(MU_GC, abs=4 * se_mu)
    assert cand["params"]["sigma"] == pytest.approx(SIGMA_GC, rel=0.1)


# --- stage 2: failure models --------------------------------------------------------------------
def _points(records, mode, key):
    return pytest.approx(np.array([[float(s), rec["modes"][mode][key]] for s, rec in zip(SLOPES, records)]),
                         rel=1e-12)


def test_failure_model_fits_the_bound_points_and_keeps_the_nominal_alternative(records):
    model = build_failure_model(GROUP, records, records[0], QQ)
    inst = model["modes"]["instability"]
    assert inst["kind"] == "cdf" and inst["family"] == "lognormal" and inst["bound"] == "upper95"
    assert np.array(inst["points"]) == _points(records, "instability", "upper_bound")
    alt = inst["alternative"]
    assert alt["bound"] == "nominal"
    assert np.array(alt["points"]) == _points(records, "instability", "estimate")
    # the nominal fit recovers the toy's lognormal; the bound fit lies left of it (higher P)
    assert alt["params"]["mu"] == pytest.approx(MU_L, abs=0.1)
    assert alt["params"]["sigma"] == pytest.approx(SIGMA_L, rel=0.15)
    assert inst["params"]["median"] < alt["params"]["median"]
    for mode in TRENDS:
        tr = model["modes"][mode]
        assert tr["kind"] == "trend" and tr["bound"] == "upper95"
        assert np.array(tr["points"]) == _points(records, mode, "upper_bound")
    gc = model["modes"]["ground_contact"]
    assert gc["kind"] == "clearance_normal" and gc["case"] == "RLL-S08-F-R-L"
    assert gc["mean"] == pytest.approx(MU_GC, abs=0.05) and gc["std"] == pytest.approx(SIGMA_GC, rel=0.1)


def test_nominal_trends_recover_the_toy_exponentials(records):
    model = build_failure_model(GROUP, records, records[0], {**QQ, "failure_model_bound": "nominal"})
    for mode, (a, b) in TRENDS.items():
        tr = model["modes"][mode]
        assert tr["bound"] == "nominal"
        assert np.array(tr["points"]) == _points(records, mode, "estimate")
        # ln P has standard error <= 0.1 per point here: b within 0.015 /deg, a within 35 %
        assert tr["b"] == pytest.approx(b, abs=0.015), mode
        assert tr["a"] == pytest.approx(a, rel=0.35), mode
        assert np.sign(tr["b"]) == np.sign(b)
    inst = model["modes"]["instability"]
    assert inst["bound"] == "nominal" and inst["alternative"]["bound"] == "upper95"
    assert inst["params"]["mu"] == pytest.approx(MU_L, abs=0.1)


# --- stage 2b: the same failure models by weighted MLE over the touchdowns ----------------------
def test_mle_curves_recover_the_toy_laws_and_their_bands_cover_them(mle_model):
    """Every touchdown of the five cases enters; the band is the bootstrap's 95 % point."""
    modes = mle_model["modes"]
    inst = modes["instability"]
    assert (inst["kind"], inst["family"], inst["fit"]) == ("cdf", "lognormal", "mle")
    # ESS ~ 600 per case, P 10-50 %: per-case SE ~ 0.02; the curve pools five cases
    assert inst["params"]["mu"] == pytest.approx(MU_L, abs=0.1)
    assert inst["params"]["sigma"] == pytest.approx(SIGMA_L, rel=0.15)
    for mode, (a, b) in TRENDS.items():
        tr = modes[mode]
        assert (tr["kind"], tr["fit"]) == ("trend", "mle")
        assert tr["b"] == pytest.approx(b, abs=0.015), mode
        assert tr["a"] == pytest.approx(a, rel=0.35), mode
    for mode in ("instability", *TRENDS):
        m = modes[mode]
        band = m["upper"]
        s = np.array(SLOPES, float)
        up = np.interp(s, band["slope_deg"], band["p"])
        truth = np.array([p_true(mode, x) for x in s])
        est = (stats.norm.cdf((np.log(s) - m["params"]["mu"]) / m["params"]["sigma"]) if mode == "instability"
               else m["a"] * np.exp(m["b"] * s))
        assert np.all(up >= est) and np.all(up < est + 0.1), mode        # a band above the estimate
        assert np.all(up > truth - 0.01), mode                           # covering the truth (statistically)
    # the per-case counts it was fitted to are every touchdown's
    assert [c[2] for c in inst["cases"]] == [N] * len(SLOPES)


def test_joint_any_failure_of_independent_modes_matches_the_product(mle_model, records):
    """The toy's modes hang on different conditions (v_v, azimuth, roll, v_h): independent, so the
    union counted per touchdown agrees with 1 - prod(1 - P_m) within Monte Carlo error."""
    joint = mle_model["joint"]
    assert joint["modes"] == ["instability", "primary_stroke", "secondary_compression", "secondary_tension"]
    for (s, est, product), rec in zip(joint["check_joint_vs_product"], records):
        truth = 1.0 - np.prod([1.0 - p_true(m, s) for m in joint["modes"]])
        assert est == pytest.approx(truth, abs=4 * _se(truth, rec["ess"])), s
        assert est == pytest.approx(product, abs=4 * _se(truth, rec["ess"])), s


# --- stage 3: one pixel through eq. 8.1-8.7 by hand ----------------------------------------------
def _terrain():
    # pixel (0, 0) is the worked example of 8.2.1 (S = 11.3 deg, sigma_S = 1.2 deg, eta = 20)
    return TerrainLayers(
        slope_deg=np.array([[11.3, 5.0, 18.0], [24.0, 2.0, np.nan]]),
        slope_sigma_deg=np.array([[1.2, 0.5, 2.0], [1.0, 0.4, 1.0]]),
        roughness_m=np.array([[0.30, 0.0, 0.10], [0.45, -0.05, np.nan]]),
        roughness_sigma_m=np.array([[0.05, 0.02, 0.03], [0.05, 0.01, 0.02]]),
        n_inliers=np.array([[20, 30, 15], [25, 40, 20]], dtype=float))


def test_one_pixel_by_hand(records):
    model = build_failure_model(GROUP, records, records[0], QQ)["modes"]
    maps = failure_maps(model, _terrain(), which="upper")   # the curves fitted to the 95 % points (8.2)
    t = stats.t.ppf(0.95, 19)                      # one-sided, eta - 1 = 19 dof (8.2.1 reading)
    half = 1.2 / math.sqrt(20) * t
    s_ub, s_lb = 11.3 + half, 11.3 - half
    assert s_ub == pytest.approx(11.76, abs=0.005)  # the thesis's worked S_ub (8.2.1)
    inst = model["instability"]["params"]
    hand = {
        "instability": stats.norm.cdf((math.log(s_ub) - inst["mu"]) / inst["sigma"]),       # eq. 8.1 at S_ub
        "primary_stroke": model["primary_stroke"]["a"] * math.exp(model["primary_stroke"]["b"] * s_ub),   # 8.3
        "secondary_compression": model["secondary_compression"]["a"]
        * math.exp(model["secondary_compression"]["b"] * s_ub),
        "secondary_tension": model["secondary_tension"]["a"] * math.exp(model["secondary_tension"]["b"] * s_lb),
        # eq. 8.4-8.7: x_gc ~ N(mu_gc - R, sigma_gc^2 + sigma_R^2), contact if x_gc <= 0
        "ground_contact": stats.norm.cdf(-(model["ground_contact"]["mean"] - 0.30)
                                         / math.hypot(model["ground_contact"]["std"], 0.05)),
    }
    for mode in MODES:
        assert maps[mode][0, 0] == pytest.approx(hand[mode], rel=1e-9), mode
    any_fail = 1.0 - np.prod([1.0 - hand[m] for m in MODES])
    assert composite_map(maps)[0, 0] == pytest.approx(any_fail, rel=1e-9)
    # the nodata pixel stays unassessed in every map and the composite
    assert all(np.isnan(maps[m][1, 2]) for m in MODES) and np.isnan(composite_map(maps)[1, 2])


def test_maps_of_the_bound_models_sit_above_the_true_law(records):
    """Upper-bound fits at the conservative slope bound: never (statistically) below the toy's truth."""
    model = build_failure_model(GROUP, records, records[0], QQ)["modes"]
    nominal = build_failure_model(GROUP, records, records[0], {**QQ, "failure_model_bound": "nominal"})["modes"]
    terrain = _terrain()
    # the pixels inside the fitted slope range 8-24 deg
    pix = [(0, 0), (0, 2), (1, 0)]
    t = stats.t.ppf(0.95, terrain.n_inliers - 1)
    half = terrain.slope_sigma_deg / np.sqrt(terrain.n_inliers) * t
    s_ub, s_lb = terrain.slope_deg + half, terrain.slope_deg - half
    for mode in ("instability", "primary_stroke", "secondary_compression", "secondary_tension"):
        up, nom = failure_map(mode, model[mode], terrain, which="upper"), failure_map(mode, nominal[mode], terrain)
        at = s_lb if mode == "secondary_tension" else s_ub
        truth = p_instability(at) if mode == "instability" else p_trend(mode, at)
        for ij in pix:
            assert up[ij] > nom[ij], (mode, ij)
            assert nom[ij] == pytest.approx(truth[ij], abs=0.04), (mode, ij)   # ~4 SE of the points
            assert up[ij] > truth[ij] - 0.01, (mode, ij)


# --- stage 4: the safety table (eq. 1.3) -------------------------------------------------------
def test_landing_safety_of_the_maps_by_hand(records):
    model = build_failure_model(GROUP, records, records[0], QQ)["modes"]
    maps = failure_maps(model, _terrain())
    p_land = np.array([[0.30, 0.20, 0.10], [0.20, 0.05, 0.10]])     # 0.95 in the zone, 0.05 outside
    grid = Affine(10.0, 0.0, 1000.0, 0.0, -10.0, 2000.0)           # cells = pixels
    for mode in (*MODES, "any"):
        f = composite_map(maps) if mode == "any" else maps[mode]
        res = landing_safety(p_land, aggregate_to_cells(f, grid, grid, p_land.shape))
        ok = np.isfinite(f)
        assert res.p_fail == pytest.approx(float(np.sum(p_land[ok] * f[ok])), rel=1e-12), mode
        assert res.p_safe == pytest.approx(float(np.sum(p_land[ok] * (1.0 - f[ok]))), rel=1e-12), mode
        assert res.p_nodata == pytest.approx(0.10, rel=1e-12)      # the nodata pixel's mass
        assert res.p_outside == pytest.approx(0.05, rel=1e-9)
        assert res.p_safe + res.p_fail + res.p_nodata + res.p_outside == pytest.approx(1.0, abs=1e-12)
