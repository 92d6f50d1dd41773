"""The Snakemake report of the CI case study, opened in headless chromium as a person would: every
figure and table the workflow declares is listed, and its caption shows.

The report is LANDSAFE_REPORT_HTML when set (.ci/run builds it in a venv with only
``pip install -e .``, README command (1)), else it is built here from the local CI run."""

from __future__ import annotations

import html
import json
import os
import re
from pathlib import Path

import pytest

from browser_helpers import REPORT_PROBE, probe_text, require_chromium
from workflow_helpers import run_snakemake

pytestmark = [pytest.mark.workflow, pytest.mark.browser]


def _plain(text: str) -> str:
    """Text without tags and without any white space (the browser lays markup out its own way)."""
    return re.sub(r"\s+", "", html.unescape(re.sub(r"<[^>]+>", "", text)))


@pytest.fixture(scope="module")
def report(ci_run) -> Path:
    given = os.environ.get("LANDSAFE_REPORT_HTML")
    if given:
        return Path(given)
    run_snakemake(ci_run, "--report", "results/report.html", "--configfile", "config/ci.yaml")
    return ci_run / "results" / "report.html"


def test_report_lists_every_figure_with_its_caption(report):
    exe = require_chromium()
    page = report.read_text()
    results = json.loads(re.search(r"var results = (\{.*?\});\n", page).group(1))
    # every figure the run wrote is in the report (the report's own data, checked against the files)
    figures = {str(p.relative_to(report.parent.parent)) for p in report.parent.rglob("*.png")}
    assert figures and figures <= set(results), sorted(figures - set(results))
    assert "results/assessment/ci-site/safety.csv" in results

    shown = probe_text(exe, report, REPORT_PROBE)
    assert "PROBE DONE" in shown and "MISSING" not in shown, shown[-2000:]
    # innerText holds no markup: stripping "tags" from it would eat the text between a caption's
    # "<= x" and the next ">" (the encounter and safety captions have both)
    flat = re.sub(r"\s+", "", shown)
    missing = []
    for path, item in results.items():
        caption = _plain(item["caption"])
        assert caption, f"{path}: empty caption"
        if path not in shown or caption[:60] not in flat:
            missing.append(path)
    assert missing == [], f"not shown with its caption in chromium: {missing}"
