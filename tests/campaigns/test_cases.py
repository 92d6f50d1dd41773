"""Case ids of the thesis (6.2.1, Table 6-7, 8.2)."""

import pytest

from landsafe.campaigns.cases import CaseIdError, config_cases, format_case, group_cases, parse_case, parse_feature
from landsafe.campaigns.config import AnalysisGroup


def test_parse_and_format_round_trip():
    c = parse_case("LEM-4C-S15-F-R-L")
    assert (c.lander, c.slope_deg, c.feature.kind, c.soil, c.gravity) == ("LEM-4C", 15, "flat", "R", "L")
    assert c.id == "LEM-4C-S15-F-R-L" == format_case("LEM-4C", 15, "F", "R", "L")
    r = parse_case("RLL-S25-C40-R-L")
    assert r.lander == "RLL" and r.feature.kind == "crater" and r.feature.diameter == pytest.approx(4.0)
    assert format_case("RLL", 0, "F", "S", "L") == "RLL-S00-F-S-L"


def test_feature_sizes_follow_table_6_7():
    b = parse_feature("B05")
    assert b.kind == "boulder" and b.height == pytest.approx(0.5) and b.diameter == pytest.approx(1.0)  # h/d = 0.5
    assert parse_feature("C25").diameter == pytest.approx(2.5)
    assert parse_feature("F").diameter == 0.0
    assert type(b.build()).__name__ == "HalfSphereBoulder" and b.build().diameter == pytest.approx(1.0)


@pytest.mark.parametrize("bad", ["RLL-S5-F-R-L", "RLL-S05-X-R-L", "RLL-S05-B5-R-L", "S05-F-R-L", "RLL-S05-F-R",
                                 "RLL-S05-F-rigid-L", "RLL-S05-B00-R-L"])
def test_malformed_ids_are_rejected(bad):
    with pytest.raises(CaseIdError):
        parse_case(bad)


def test_groups_make_one_case_per_slope():
    g = AnalysisGroup(lander="LEM-4C", feature="B05", slopes_deg=[10, 0, 5])
    assert g.name == "LEM-4C-B05-R-L"
    assert group_cases(g) == ["LEM-4C-S00-B05-R-L", "LEM-4C-S05-B05-R-L", "LEM-4C-S10-B05-R-L"]
    g2 = AnalysisGroup(name="RLL-C40-R-L", lander="RLL", feature="C40", slopes_deg=[15, 20],
                       clearance_case="RLL-S00-F-S-L")
    assert config_cases({"analysis_groups": [g2.model_dump(), g2.model_dump()]}) == \
        ["RLL-S15-C40-R-L", "RLL-S20-C40-R-L", "RLL-S00-F-S-L"]
    with pytest.raises(ValueError, match="slopes_deg"):
        AnalysisGroup(lander="RLL", slopes_deg=[5, 5])
    with pytest.raises(ValueError):
        AnalysisGroup(lander="RLL", slopes_deg=[5], clearance_case="nonsense")
