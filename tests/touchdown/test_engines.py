"""The Drake engine (``touchdown.engine: drake``) against mechanics and against the compiled loop.

The fast subset of the cross-check; the full one is ``python -m landsafe.bench engines``
(docs/touchdown.md, "The Drake engine")."""

from __future__ import annotations

import numpy as np
import pytest

from landsafe.touchdown import TouchdownConditions, simulate_touchdown
from landsafe.touchdown.config import TouchdownConfig
from landsafe.touchdown.soils import GRAVITY
from landsafe.terrain.features import HalfSphereBoulder
from landsafe.touchdown.terrain import feature_terrain, plane_terrain

DRAKE = TouchdownConfig(engine="drake")


def test_vertical_flat_drop_agrees_with_the_compiled_loop(lem4c):
    """2 m/s level drop, lunar g: both stable, same peak primary stroke within 10 % (the pad's own
    body and Drake's contact change the impact, not the absorbed energy), the Drake legs
    symmetric to 1 %."""
    cond = TouchdownConditions(v_vertical=2.0)
    comp = simulate_touchdown(lem4c, plane_terrain(0.0), cond, "R", "L", TouchdownConfig(t_max=0.3))
    drake = simulate_touchdown(lem4c, plane_terrain(0.0), cond, "R", "L", DRAKE.model_copy(update={"t_max": 0.3}),
                               record=True)
    assert comp.status == drake.status == "stable"
    s_c, s_d = comp.measures["primary_stroke"], drake.measures["primary_stroke"]
    assert s_d == pytest.approx(s_c, rel=0.10)
    per_leg = drake.timeseries.primary_stroke.max("time").values
    assert per_leg.max() - per_leg.min() < 0.01 * per_leg.max()
    assert drake.measures["stability_distance"] == pytest.approx(comp.measures["stability_distance"], rel=0.02)


def test_free_fall_before_contact_is_exact(lem4c):
    """Airborne, the discrete plant's sink speed grows by g dt per step exactly; no force acts."""
    g = GRAVITY["L"]
    settings = DRAKE.model_copy(update={"t_max": 0.04, "initial_gap": 0.2, "record_every": 1})
    res = simulate_touchdown(lem4c, plane_terrain(0.0), TouchdownConditions(v_vertical=1.0), "R", "L", settings,
                             record=True)
    ds = res.timeseries
    dt = settings.drake_time_step
    assert res.status == "failed" and res.reason == "no ground contact within t_max"  # still airborne
    np.testing.assert_allclose(np.diff(ds.vz.values), -g * dt, rtol=1e-9, atol=1e-12)
    assert float(ds.pad_normal_force.max()) == 0.0
    assert float(np.abs(ds.primary_stroke).max()) < 1e-9  # the legs hang on their end stops
    again = simulate_touchdown(lem4c, plane_terrain(0.0), TouchdownConditions(v_vertical=1.0), "R", "L", settings,
                               record=True)
    np.testing.assert_array_equal(again.timeseries.z.values, ds.z.values)  # deterministic, cached diagram reused


def test_static_rest_on_flat_ground_carries_the_weight(lem4c):
    """Set down with zero speed on flat rock (rest stop held off): averaged over the last half
    second the pads carry m g (momentum balance of a lander that has settled), and it stays put."""
    from landsafe.touchdown.plant import build_model

    settings = DRAKE.model_copy(update={"t_max": 1.0, "initial_gap": 0.0, "rest_hold": 5.0, "record_every": 1})
    res = simulate_touchdown(lem4c, plane_terrain(0.0), TouchdownConditions(), "R", "L", settings, record=True)
    assert res.status == "stable"
    ds = res.timeseries
    carried = ds.pad_normal_force.sum("leg").where(ds.time > 0.5, drop=True).mean()
    assert float(carried) == pytest.approx(build_model(lem4c).total_mass * GRAVITY["L"], rel=0.01)
    assert res.measures["final_drift"] < 1e-4


def test_drop_test_3_outcome_agrees(lem4c):
    """Table 4-2 test 3 (1-2-1 into the kerb, 20 deg, Earth g) is stable on both engines."""
    from landsafe.touchdown.validation import run_drop_test

    comp = run_drop_test(lem4c, 3)
    drake = run_drop_test(lem4c, 3, settings=DRAKE)
    assert comp.status == drake.status == "stable"
    assert drake.measures["primary_stroke"] == pytest.approx(comp.measures["primary_stroke"], rel=0.25)


def test_a_pad_slapping_flat_is_not_a_diverged_run(lem4c, monkeypatch):
    """Drop test 3 at ramp friction 0.2 and contact damping 0.05: pad 1 lands on its rim and slaps
    flat on its free ball joint at more than 100 rad/s. That is the pad's own motion, not a
    runaway lander: the run goes on (the bound is on the compiled loop's generalised speeds)."""
    import landsafe.touchdown.drake_engine as drake_engine
    from landsafe.touchdown.config import ValidationConfig
    from landsafe.touchdown.kernel import _MAX_SPEED
    from landsafe.touchdown.validation import run_drop_test

    fastest = {"pad": 0.0, "lander": 0.0}
    monitor = drake_engine._Drive._monitor

    def watched(self, root):
        v = self.b.plant.GetVelocities(self.pc)
        fastest["pad"] = max(fastest["pad"], float(np.abs(v[~self.lander_speeds]).max()))
        fastest["lander"] = max(fastest["lander"], float(np.abs(v[self.lander_speeds]).max()))
        return monitor(self, root)

    monkeypatch.setattr(drake_engine._Drive, "_monitor", watched)
    settings = DRAKE.model_copy(update={"t_max": 0.25, "contact_damping_ratio": 0.05})
    res = run_drop_test(lem4c, 3, settings=settings, cfg=ValidationConfig(mu_ramp=0.2))
    assert fastest["pad"] > _MAX_SPEED > 10.0 * fastest["lander"]
    assert res.status != "failed", res.reason


def test_unsupported_inputs_name_the_engine_key(lem4c):
    with pytest.raises(ValueError, match="touchdown.engine"):
        simulate_touchdown(lem4c, plane_terrain(0.0), TouchdownConditions(), "S", "L", DRAKE)
    boulder = feature_terrain(HalfSphereBoulder(0.5))
    with pytest.raises(ValueError, match="touchdown.engine"):
        simulate_touchdown(lem4c, boulder, TouchdownConditions(), "R", "L", DRAKE)
