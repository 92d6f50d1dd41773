"""Per-case statistics and group failure models on synthetic campaigns (analytic 'simulator')."""

import numpy as np
import pytest

from landsafe.campaigns.config import SamplingConfig
from landsafe.campaigns.sampling import ranges_si, sample_conditions
from landsafe.campaigns.aggregate import aggregate_shards
from landsafe.campaigns.shards import SampleResult, run_shard
from landsafe.stats.case_statistics import case_statistics
from landsafe.stats.failure_models import build_failure_model

RANGES = ranges_si(SamplingConfig(proposal="shell").ranges)  # shell campaigns on Table 6-1's box
MEASURES = {"stability_distance": ("m", "d_stab"), "ground_clearance": ("m", "d_gc"),
            "primary_stroke": ("m", "s_ps"), "secondary_tension": ("m", "s_ss,t"),
            "secondary_compression": ("m", "s_ss,c")}
LIMITS = {"instability": 0.0, "ground_contact": 0.0, "primary_stroke": 0.25, "secondary_tension": 0.05,
          "secondary_compression": 0.06}


def synthetic_case(slope_deg, n=400):
    """A toy lander: stability shrinks with slope and speed; strokes grow with v_v."""
    s = np.radians(slope_deg)

    def simulate(c):
        if c["v_vertical"] > 2.97:
            raise RuntimeError("diverged")
        d = 0.6 - 1.6 * s - 0.25 * c["v_horizontal"] * (1 + np.cos(c["azimuth"])) - 0.1 * (c["v_vertical"] - 2)
        return SampleResult("stable" if d > 0 else "unstable", "", {
            "stability_distance": d, "ground_clearance": 0.55 - 0.02 * (c["v_vertical"] - 2) - 0.05 * abs(c["pitch"]),
            "primary_stroke": 0.06 * c["v_vertical"] ** 2, "secondary_tension": 0.02 + 0.01 * c["v_vertical"] * (1 - s),
            "secondary_compression": 0.02 + 0.015 * c["v_vertical"] * (1 + s)})

    case = f"TOY-S{slope_deg:02d}-F-R-L"
    idx = list(range(n))
    ds = aggregate_shards([run_shard(sample_conditions(5, case, idx, RANGES), idx, simulate, MEASURES)], n, RANGES)
    ds.attrs["case_id"] = case
    return ds


def test_case_record_modes_bounds_and_failed_runs():
    ds = synthetic_case(10)
    rec = case_statistics(ds, LIMITS)
    assert rec["status_counts"]["failed"] > 0
    for mode, m in rec["modes"].items():
        assert 0.0 <= m["estimate"] <= m["upper_bound"] <= 1.0, mode
        assert m["ess"] < m["n"] == 400
    # the failed runs are counted as failures by default, excluded on request
    excl = case_statistics(ds, LIMITS, settings={"failed_runs": "exclude"})
    assert excl["modes"]["primary_stroke"]["estimate"] < rec["modes"]["primary_stroke"]["estimate"]
    assert rec["distributions"]["ground_clearance"]["best"] == "normal"
    assert rec["gnc_mass_in_sampled_range"]["total"] == pytest.approx(0.9919, abs=5e-4)


def test_gnc_change_reweights_without_resimulating():
    ds = synthetic_case(10)
    wide = case_statistics(ds, LIMITS)
    tight_v = case_statistics(ds, LIMITS, gnc={"v_vertical": {"distribution": "normal", "mean": 1.5, "three_sigma": 0.5}})
    # a softer touchdown lowers the stroke exceedance
    assert tight_v["modes"]["primary_stroke"]["estimate"] < wide["modes"]["primary_stroke"]["estimate"]


def test_failure_model_of_a_group():
    records = [case_statistics(synthetic_case(s, 300), LIMITS) for s in (5, 10, 15, 20, 25)]
    group = {"name": "TOY-F-R-L", "lander": "TOY", "feature": "F", "soil": "R", "gravity": "L",
             "slopes_deg": [5, 10, 15, 20, 25], "clearance_case": None}
    model = build_failure_model(group, records, records[0], {"curve_fit": "qq95"})
    inst = model["modes"]["instability"]
    assert inst["kind"] == "cdf" and inst["family"] == "lognormal" and inst["bound"] == "upper95"
    p = [q for _, q in inst["points"]]
    assert p == sorted(p)  # instability grows with slope
    assert inst["params"]["sigma"] > 0 and inst["gof"]["r"] > 0.9
    gc = model["modes"]["ground_contact"]
    assert gc["kind"] == "clearance_normal" and gc["case"] == "TOY-S05-F-R-L"
    assert gc["mean"] == pytest.approx(0.55, abs=0.01)
    for mode in ("primary_stroke", "secondary_tension", "secondary_compression"):
        assert model["modes"][mode]["kind"] in ("trend", "none", "case_bounds")  # case_bounds: a refused fit
    # too few usable points -> "none" with a reason, never an exception
    few = build_failure_model({**group, "slopes_deg": [5]}, records[:1], None, {"curve_fit": "qq95"})
    assert few["modes"]["instability"]["kind"] == "none" and few["modes"]["instability"]["reason"]


def test_mle_failure_model_of_a_group_needs_and_uses_the_touchdowns():
    from landsafe.stats.failure_models import campaign_touchdowns

    data = [synthetic_case(s, 300) for s in (5, 10, 15, 20, 25)]
    records = [case_statistics(ds, LIMITS) for ds in data]
    group = {"name": "TOY-F-R-L", "lander": "TOY", "feature": "F", "soil": "R", "gravity": "L",
             "slopes_deg": [5, 10, 15, 20, 25], "clearance_case": None}
    with pytest.raises(ValueError, match="group TOY-F-R-L: statistics.curve_fit 'mle' fits the touchdowns"):
        build_failure_model(group, records, records[0])
    touchdowns = [campaign_touchdowns(ds, rec) for ds, rec in zip(data, records)]
    settings = {"curve_bootstrap_samples": 40}
    model = build_failure_model(group, records, records[0], settings, touchdowns, touchdowns[0])
    inst = model["modes"]["instability"]
    assert model["curve_fit"] == "mle" and inst["fit"] in ("mle", "case_bounds")
    assert [c[2] for c in inst.get("cases", [[0, 0, 300]] * 5)] == [300] * 5
    # every touchdown counted: the exceedances are the records' own
    assert inst["n_exceedances"] == sum(r["modes"]["instability"]["n_exceeding"] for r in records)
    assert model["modes"]["ground_contact"]["upper"]["kind"] == "clearance_box"
    # one slope: no curve; the per-case bound model, labelled with the refusal
    few = build_failure_model({**group, "slopes_deg": [5]}, records[:1], None, settings, touchdowns[:1])
    one = few["modes"]["instability"]
    assert one["kind"] == "case_bounds" and ("needs >= 3 distinct slopes" in one.get("fit_rejected", "")
                                             or one["bound_only"])


def test_plots_are_written(tmp_path):
    from landsafe.stats.case_statistics import case_weights
    from landsafe.stats.plots import plot_case_ecdf, plot_case_qq, plot_failure_model

    records = [case_statistics(synthetic_case(s, 120), LIMITS) for s in (10, 20, 30)]
    ds = synthetic_case(10, 120)
    w, _ = case_weights(ds)
    plot_case_ecdf(ds, w, records[0], tmp_path / "ecdf.png")
    plot_case_qq(ds, w, records[0], tmp_path / "qq.png")
    group = {"name": "TOY-F-R-L", "lander": "TOY", "slopes_deg": [10, 20, 30]}
    plot_failure_model(build_failure_model(group, records, records[0], {"curve_fit": "qq95"}), records,
                       tmp_path / "pfail.png")
    for name in ("ecdf.png", "qq.png", "pfail.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_failure_model_satisfies_the_assessment_reader():
    from landsafe.assessment.failure_maps import validate_mode_model

    records = [case_statistics(synthetic_case(s, 200), LIMITS) for s in (5, 10, 15, 20, 25)]
    group = {"name": "TOY-F-R-L", "lander": "TOY", "slopes_deg": [5, 10, 15, 20, 25]}
    for family in ("lognormal", "weibull"):
        model = build_failure_model(group, records, records[0], {"instability_family": family, "curve_fit": "qq95"})
        for mode, spec in model["modes"].items():
            validate_mode_model(mode, spec, where=f"{family}/{mode}")
        validate_mode_model("any", model["joint"], where=f"{family}/joint")


def test_summary_table_lists_cases_by_slope():
    from landsafe.stats.summary import markdown_table, summary_rows

    records = [case_statistics(synthetic_case(s, 100), LIMITS) for s in (20, 5)]
    rows = summary_rows(records, "instability")
    assert [r["slope_deg"] for r in rows] == [5, 20]
    assert rows[0]["estimate"] <= rows[1]["estimate"]
    table = markdown_table(rows, "instability")
    assert table.count("\n") == 3 and "TOY-S05-F-R-L" in table
    with pytest.raises(ValueError, match="unknown failure mode"):
        summary_rows(records, "tipping")


def _campaign(n, simulate, measures=MEASURES):
    case = "TOY-S10-F-R-L"
    idx = list(range(n))
    ds = aggregate_shards([run_shard(sample_conditions(5, case, idx, RANGES), idx, simulate, measures)], n, RANGES)
    ds.attrs["case_id"] = case
    return ds


def _harmless(c):
    """Every measure far inside its limit."""
    return {"stability_distance": 1.0, "ground_clearance": 1.0, "primary_stroke": 0.0, "secondary_tension": 0.0,
            "secondary_compression": 0.0}


def test_a_failed_run_counts_by_its_status_never_by_the_measures_it_left():
    """A diverged run may leave finite (meaningless) measures: with count_as_failure it exceeds
    every limit, with exclude it is left out; in neither case are its values read."""
    def simulate(c):
        return SampleResult("failed" if c["v_vertical"] > 2.5 else "stable", "", _harmless(c))

    ds = _campaign(200, simulate)
    failed = ds["status"].values == 2
    assert 0 < failed.sum() < 200
    counted = case_statistics(ds, LIMITS)
    excluded = case_statistics(ds, LIMITS, settings={"failed_runs": "exclude"})
    for mode in LIMITS:
        assert counted["modes"][mode]["n_exceeding"] == failed.sum(), mode
        assert counted["modes"][mode]["estimate"] > 0.0 and excluded["modes"][mode]["estimate"] == 0.0, mode


def test_a_measure_the_campaign_lacks_is_not_measured_and_the_others_go_on():
    measures = {k: v for k, v in MEASURES.items() if k != "primary_stroke"}
    ds = _campaign(60, lambda c: SampleResult("stable", "", {k: v for k, v in _harmless(c).items() if k in measures}),
                   measures)
    modes = case_statistics(ds, LIMITS)["modes"]
    assert modes["primary_stroke"] == {"measure": "primary_stroke", "status": "not_measured"}
    assert {m: modes[m]["status"] for m in ("secondary_tension", "secondary_compression")} == {
        "secondary_tension": "ok", "secondary_compression": "ok"}


def test_gnc_mass_outside_the_sampled_box_is_warned_with_its_value(caplog):
    ds = _campaign(60, lambda c: SampleResult("stable", "", _harmless(c)))
    wide = {"v_vertical": {"distribution": "normal", "mean": 2.0, "three_sigma": 3.0}}
    with caplog.at_level("WARNING", logger="landsafe"):
        rec = case_statistics(ds, LIMITS, gnc=wide)
    untested = 1.0 - rec["gnc_mass_in_sampled_range"]["total"]
    assert untested > 0.02
    assert [r.getMessage() for r in caplog.records if "outside the sampled ranges" in r.getMessage()] == [
        f"GNC mass outside the sampled ranges is {untested:.3g} (> 0.02): it is added to every upper bound"]
    for m in rec["modes"].values():
        assert m["upper_bound"] == pytest.approx(min(1.0, m["upper_bound_in_box"] + untested), rel=1e-12)


def test_a_campaign_without_its_sampled_ranges_is_refused():
    ds = _campaign(20, lambda c: SampleResult("stable", "", _harmless(c)))
    del ds["roll"].attrs["sampled_upper"]
    with pytest.raises(ValueError, match="campaign variable 'roll' has no sampled_lower/sampled_upper attributes"):
        case_statistics(ds, LIMITS)


def test_record_fields_status_counts_ess_and_units():
    """The record's header fields from a campaign with known statuses and equal weights' ESS."""
    def simulate(c):
        status = "failed" if c["v_vertical"] > 2.6 else "unstable" if c["v_vertical"] > 2.2 else "stable"
        return SampleResult(status, "", _harmless(c))

    ds = _campaign(80, simulate)
    rec = case_statistics(ds, LIMITS, settings={"confidence": 0.9})
    status = ds["status"].values
    assert rec["case"] == "TOY-S10-F-R-L" and rec["n_samples"] == 80
    assert rec["status_counts"] == {"stable": int((status == 0).sum()), "unstable": int((status == 1).sum()),
                                    "failed": int((status == 2).sum())}
    assert min(rec["status_counts"].values()) > 0
    assert (rec["failed_runs"], rec["confidence"]) == ("count_as_failure", 0.9)
    from landsafe.stats.case_statistics import case_weights

    w, _ = case_weights(ds)
    assert rec["ess"] == pytest.approx(w.sum() ** 2 / (w ** 2).sum(), rel=1e-12)       # Kish
    assert 1.0 < rec["ess"] < 80.0
    assert {m["units"] for m in rec["modes"].values()} == {"m"}
    assert rec["modes"]["primary_stroke"]["measure"] == "primary_stroke"
    # the distributions are the weighted identification of each measure, keyed by measure
    assert set(rec["distributions"]) == set(MEASURES)
    del ds.attrs["case_id"]
    assert case_statistics(ds, LIMITS)["case"] == ""
