"""The one result-path helper (landsafe.paths.results) and the one `site` wildcard constraint."""

import re

import pytest

from landsafe.paths import results
from workflow_helpers import REPO


def test_results_fills_the_given_wildcards_and_keeps_the_others():
    assert results("terrain/{site}/slope.tif") == "results/terrain/{site}/slope.tif"
    assert results("terrain/{site}/slope.tif", site="ci-site") == "results/terrain/ci-site/slope.tif"
    assert results("assessment/{site}/failure_{mode}.tif", mode="instability") == \
        "results/assessment/{site}/failure_instability.tif"
    with pytest.raises(ValueError, match="case"):
        results("terrain/{site}/slope.tif", case="x")


def test_rules_name_results_and_the_site_constraint_only_through_the_helpers():
    rules = {p.name: p.read_text() for p in (REPO / "workflow" / "rules").glob("*.smk")}
    code = {name: "\n".join(ln for ln in text.splitlines() if not ln.lstrip().startswith("#"))
            for name, text in rules.items()}
    assert not [n for n, text in code.items() if '"results/' in text], "a rule types a result path by hand"
    block = re.compile(r"wildcard_constraints:\n(?:\s+\w+=[^\n]+\n)*?\s+site=([^\n]+),")
    # the per-rule constraints of synthetic_site / prepare_dtm choose which rule makes a site, not its name
    constraints = [(n, m) for n, text in code.items() for m in block.findall(text) if "site_constraint" not in m]
    assert constraints == [("common.smk", "SITE_PATTERN")]
