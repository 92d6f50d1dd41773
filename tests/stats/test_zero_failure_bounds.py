"""Zero observed failures never mean zero probability (SPEC-INDEX "6.2 sampling and 6.10 bounds")."""

import numpy as np
import pytest
from test_case_statistics import LIMITS, synthetic_case

from landsafe.stats import plots
from landsafe.stats.case_statistics import case_statistics
from landsafe.stats.failure_models import build_failure_model

#: the toy never strokes 10 m nor reaches d_stab <= -10 m: both modes see 0 exceedances
NEVER = {**LIMITS, "instability": -10.0, "primary_stroke": 10.0}
#: its diverged runs (v_v > 2.97) are left out, so that they are not counted as exceedances; the
#: thesis's QQ fits (the MLE path's bound-only model: tests/stats/test_bound_only_model.py)
SETTINGS = {"failed_runs": "exclude", "curve_fit": "qq95"}
GROUP = {"name": "TOY-F-R-L", "lander": "TOY", "feature": "F", "soil": "R", "gravity": "L", "slopes_deg": [5, 10, 20]}


@pytest.fixture(scope="module")
def records():
    return [case_statistics(synthetic_case(s, n=300), NEVER, settings=SETTINGS) for s in GROUP["slopes_deg"]]


def test_case_bound_at_zero_exceedances_is_exact(records):
    """0 of N: w_max (1 - 0.05^(1/N)) + the GNC mass outside the box; on the shell of Table 6-1
    w_max = |B| max p = 37.74 (the Gaussian peaks over the uniform density), not the largest sampled weight."""
    for rec in records:
        m = rec["modes"]["primary_stroke"]
        assert rec["proposal"] == "shell" and rec["w_max"] == pytest.approx(37.74, abs=0.01)
        assert rec["w_max"] > rec["largest_sampled_weight"]
        assert m["estimate"] == 0.0 and m["n_exceeding"] == 0 and m["upper_bound_wald"] == 0.0
        assert m["bound_rule"] == "zero_failure_w_max" and m["bound_sample_size"] == m["n"]
        assert m["upper_bound_in_box"] == pytest.approx(rec["w_max"] * (1.0 - 0.05 ** (1.0 / m["n"])), rel=1e-12)
        assert m["upper_bound"] == pytest.approx(m["upper_bound_in_box"] + rec["gnc_mass_outside_box"], rel=1e-12)


@pytest.mark.parametrize("bound", ["upper95", "nominal"])
def test_never_exceeded_mode_gets_a_conservative_trend(records, bound):
    model = build_failure_model(GROUP, records, settings={**SETTINGS, "failure_model_bound": bound})
    for mode in ("primary_stroke", "instability"):
        m = model["modes"][mode]
        assert m["kind"] == "trend" and m["bound_only"] and m["n_exceedances"] == 0, mode
        assert m["bound"] == "upper95"        # 'nominal' has no positive point: the bounds are used
        bounds = [r["modes"][mode]["upper_bound"] for r in records]
        # a trend through the zero-failure bounds: within their (small, ESS-driven) spread
        fitted = m["a"] * np.exp(m["b"] * np.array(GROUP["slopes_deg"], float))
        assert fitted == pytest.approx(bounds, rel=0.25)
        assert m["n"] < 300 and 0 < m["ess"] < m["n"]       # the diverged runs are excluded
    assert "no unstable touchdown observed" in model["modes"]["instability"]["cdf_error"]
    # a mode with exceedances is not bound-only
    comp = model["modes"]["secondary_compression"]
    assert comp["kind"] == "trend" and comp["bound_only"] is False and comp["n_exceedances"] > 0


def test_plotted_bound_markers_are_positive(records, monkeypatch, tmp_path):
    captured = {}
    monkeypatch.setattr(plots, "_save", lambda fig, path: captured.setdefault("fig", fig))
    model = build_failure_model(GROUP, records, settings=SETTINGS)
    plots.plot_failure_model(model, records, tmp_path / "pfail.png")
    axes = {ax.get_title().split(" ")[0]: ax for ax in captured["fig"].axes}
    for mode in ("primary_stroke", "instability"):
        bound_lines = [ln for ln in axes[mode].get_lines() if ln.get_marker() == "^"]
        assert len(bound_lines) == 1
        y = np.asarray(bound_lines[0].get_ydata(), float)
        assert y.size == 3 and np.all(y > 0), mode
