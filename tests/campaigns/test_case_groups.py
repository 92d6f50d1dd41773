"""Cases of groups and configs (dicts and models), and the feature descriptions of a case file."""

from __future__ import annotations

from types import SimpleNamespace

from landsafe.campaigns.cases import case_groups, config_cases, parse_feature
from landsafe.campaigns.config import AnalysisGroup

G1 = AnalysisGroup(name="RLL-C40-R-L", lander="RLL", feature="C40", soil="R", gravity="L", slopes_deg=[30, 20],
                   clearance_case="RLL-S00-F-S-L")
G2 = AnalysisGroup(name="RLL-F-S-L", lander="RLL", feature="F", soil="S", gravity="L", slopes_deg=[0, 10])


def test_case_groups_by_name():
    assert case_groups([G1, G2.model_dump()]) == {"RLL-C40-R-L": ["RLL-S20-C40-R-L", "RLL-S30-C40-R-L"],
                                                  "RLL-F-S-L": ["RLL-S00-F-S-L", "RLL-S10-F-S-L"]}


def test_config_cases_of_a_model_and_of_a_dict():
    want = ["RLL-S20-C40-R-L", "RLL-S30-C40-R-L", "RLL-S00-F-S-L", "RLL-S10-F-S-L"]   # no repeats
    assert config_cases(SimpleNamespace(analysis_groups=[G1, G2])) == want
    assert config_cases({"analysis_groups": [G1.model_dump(), G2.model_dump()]}) == want


def test_feature_descriptions():
    assert parse_feature("B05").describe() == "half-sphere boulder, height 0.5 m, diameter 1 m"
    assert parse_feature("C40").describe() == "Pike crater, diameter 4 m"
    assert parse_feature("F").describe() == "flat plane"
