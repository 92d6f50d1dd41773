"""Target lists and config errors of the assessment rules (no Snakemake needed)."""

import pytest

from landsafe.assessment.targets import assessment_targets, failure_model_file
from landsafe.config import config_dict, load_config


def cfg(**assessment):
    return config_dict(load_config({"sites": {"a": {"dtm": "a.tif"}, "b": {"dtm": "b.tif"}},
                                    "analysis_groups": [{"name": "RLL-C40-R-L", "lander": "RLL", "feature": "C40",
                                                         "slopes_deg": [15]}],
                                    "assessment": assessment}, check_landers=False, check_sites=False))


def test_targets_cover_every_site_and_mode():
    t = assessment_targets(cfg())
    assert "results/assessment/a/failure_instability.tif" in t and "results/assessment/b/safety.md" in t
    # per site: five modes' estimate and 95 % bound maps and the site outputs (composite and its bound, ...)
    assert len(t) == 2 * (2 * 5 + 9)
    assert "results/assessment/a/failure_instability_upper.tif" in t and "results/assessment/b/composite_upper.tif" in t
    assert all("/b/" not in p for p in assessment_targets(cfg(sites=["a"])))


def test_config_errors_name_the_key(tmp_path, monkeypatch):
    with pytest.raises(ValueError, match=r"assessment.sites.*\['zz'\]"):
        assessment_targets(cfg(sites=["zz"]))
    c = cfg(failure_models={"instability": "nope"})
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError, match="assessment.failure_models.instability"):
        failure_model_file(c, "instability")
    (tmp_path / "results/failure_models").mkdir(parents=True)
    (tmp_path / "results/failure_models/nope.json").write_text("{}")   # models brought along
    assert failure_model_file(c, "instability") == "results/failure_models/nope.json"
    assert failure_model_file(c, "ground_contact") == "results/failure_models/RLL-C40-R-L.json"
