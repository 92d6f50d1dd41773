"""Load-limiter design rule (SPEC-INDEX "RLL leg geometry"): the secondaries stay elastic until the primary crushes."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import pytest
import yaml

from landsafe.lander import leg_statics, load_lander_spec, secondary_strut_length
from landsafe.lander.leg_statics import MAX_YIELD_RATIO, LoadLimiterWarning
from landsafe.lander.spec import LanderSpec

LANDERS = Path(__file__).resolve().parents[2] / "config" / "landers"
FILES = sorted(LANDERS.glob("*.yaml"))


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_every_shipped_lander_meets_the_rule(path):
    with warnings.catch_warnings():
        warnings.simplefilter("error", LoadLimiterWarning)
        spec = load_lander_spec(path)
    assert leg_statics(spec).yield_ratio <= MAX_YIELD_RATIO


def test_rll_ratio_and_member_length():
    spec = load_lander_spec(LANDERS / "rll.yaml")
    s = leg_statics(spec)
    assert s.yield_ratio == pytest.approx(0.866, abs=0.005)        # rll.yaml header
    assert math.degrees(s.strut_tilt) == pytest.approx(26.0, abs=0.05)
    # the azimuth offset is the one that keeps the member at body 1.24 m + rod 0.135 m
    assert secondary_strut_length(spec) == pytest.approx(1.375, abs=1e-3)


def _former_rll(tmp_path: Path) -> Path:
    """The RLL with its legs on the platform's top edge (the layout before the design rule)."""
    data = yaml.safe_load((LANDERS / "rll.yaml").read_text())
    data["leg"]["primary_attachment"]["radial"] = 1.280
    data["leg"]["junction_distance"] = 1.600
    data["leg"]["secondary_attachment"].update(radial=1.280, azimuth_offset_deg=35.75)
    data["leg"]["footpad_joint"]["height"] = -0.700
    path = tmp_path / "former_rll.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_a_spec_breaking_the_rule_warns_with_its_ratio(tmp_path):
    path = _former_rll(tmp_path)
    with pytest.warns(LoadLimiterWarning, match=r"former_rll\.yaml: RLL .* 1\.5\d x its yield") as record:
        spec = load_lander_spec(path)
    assert leg_statics(spec).yield_ratio == pytest.approx(1.51, abs=0.01)
    assert len(record) == 1


@pytest.mark.parametrize("junction, radial, azimuth", [(1.99, 1.0, 5.0), (1.99, 1.28, 28.0), (1.6, 1.28, 35.75),
                                                       (1.2, 0.6, 40.0), (1.99, 0.3, 10.0)])
def test_no_secondary_layout_beats_the_lever_bound(tmp_path, junction, radial, azimuth):
    """Moment balance about the primary joint: ratio >= (r_FP - r_h) F_crush / (2 d cos(tilt) F_yield) (rll.yaml header).

    With the legs on the platform's top edge (r_h = 1.28 m) the bound at d = 1.99 m is 0.97, so no
    junction or azimuth there meets the rule; that is why the RLL's attachment moved out.
    """
    data = yaml.safe_load(_former_rll(tmp_path).read_text())
    data["leg"]["junction_distance"] = junction
    data["leg"]["secondary_attachment"].update(radial=radial, azimuth_offset_deg=azimuth)
    spec = LanderSpec.model_validate(data)
    s = leg_statics(spec)
    leg = spec.leg
    lever_bound = ((leg.footpad_joint.radial - leg.primary_attachment.radial)
                   * spec.primary_absorber.stages[0].limit_force
                   / (2.0 * junction * math.cos(s.strut_tilt) * s.tension_yield))
    assert s.yield_ratio >= lever_bound * (1.0 - 1e-9)
    assert lever_bound > MAX_YIELD_RATIO
