"""The configuration reference page is generated from the models: every key, with its unit and
default, as the pydantic models and the JSON Schema declare them (docs/hooks/config_reference.py)."""

from __future__ import annotations

import html
import importlib.util
import re
from pathlib import Path

import pytest

from landsafe.config import Config
from landsafe.lander.spec import LanderSpec

HOOK = Path(__file__).resolve().parents[2] / "docs" / "hooks" / "config_reference.py"


@pytest.fixture(scope="module")
def page() -> str:
    pytest.importorskip("mkdocs", reason="the docs extra is not installed (pip install -e '.[docs]')")
    spec = importlib.util.spec_from_file_location("config_reference", HOOK)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.render()


def _rows(page: str) -> dict[str, list[str]]:
    """key path -> cells (type, unit, default, constraints, description) of each table row."""
    rows = {}
    for line in page.splitlines():
        match = re.match(r"^\| <code>(.*?)</code> \| (.*) \|$", line)
        if match:
            cells = re.split(r"(?<!\\)\|", match.group(2))
            rows[html.unescape(match.group(1))] = [html.unescape(re.sub(r"<[^>]+>|`", "", c)).strip() for c in cells]
    return rows


def test_every_config_key_has_a_row_with_unit_and_description(page):
    rows = _rows(page)
    assert "sampling.n_samples" in rows and "sites.<name>.landing_zone.size" in rows
    assert "gnc.<v_vertical | v_horizontal | azimuth | roll | pitch | yaw>.three_sigma" in rows
    for section in Config.model_fields:
        assert section in rows, f"top-level key {section} missing"
    for key, cells in rows.items():
        assert len(cells) == 5, f"{key}: {cells}"
        _, unit, default, _, description = cells
        assert unit, f"{key}: no unit"
        assert description, f"{key}: no description"
        assert default, f"{key}: no default column"


def test_defaults_are_the_models(page):
    rows = _rows(page)
    n_samples = Config().sampling.n_samples
    sampling = Config.model_fields["sampling"].annotation
    assert rows["sampling.n_samples"][2] == str(n_samples)
    assert rows["sampling.n_samples"][1] == sampling.model_fields["n_samples"].json_schema_extra["unit"]
    assert rows["run.seed"][2] == str(Config().run.seed)
    assert rows["sites.<name>.dtm"][0] == "str | None", "a | inside a cell split it"
    assert rows["touchdown.dt"][1] == "s"
    assert ">= 0" in rows["run.seed"][3]


def test_lander_files_are_documented(page):
    rows = _rows(page)
    for name in LanderSpec.model_fields:
        assert name in rows, f"lander key {name} missing"


def test_schema_and_page_cover_the_same_sections(page):
    from landsafe.config import json_schema

    defs = set(json_schema()["$defs"])
    models = set(re.findall(r"Model `[\w.]+\.(\w+)`", page))
    assert defs <= models, f"in the schema, not on the page: {defs - models}"
