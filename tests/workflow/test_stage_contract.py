"""The stage contract (docs/architecture.md): one-call shims, a run_<rule> per rule, typed sections."""

from __future__ import annotations

import ast
import importlib
import pickle
import re

import pytest

from landsafe.schema import Section, typed
from landsafe.terrain.config import TerrainConfig
from workflow_helpers import REPO


def _rule_scripts() -> dict[str, str]:
    """rule name -> script file, from workflow/rules/*.smk."""
    out = {}
    for smk in (REPO / "workflow" / "rules").glob("*.smk"):
        text = smk.read_text()
        for rule, body in re.findall(r"^rule (\w+):\n(.*?)(?=^rule |\Z)", text, re.M | re.S):
            script = re.search(r'script:\s*\n\s*"\.\./\.\./scripts/(\w+)\.py"', body)
            if script:
                out[rule] = script.group(1)
    return out


def test_every_script_is_one_call_of_its_stage_run_function():
    rules = _rule_scripts()
    assert len(rules) == len(list((REPO / "scripts").glob("*.py"))) == 14
    for rule, script in rules.items():
        tree = ast.parse((REPO / "scripts" / f"{script}.py").read_text())
        body = [n for n in tree.body if not (isinstance(n, ast.Expr) and isinstance(n.value, ast.Constant))]
        assert len(body) == 2, f"scripts/{script}.py is no one-call shim"
        imp, call = body
        assert isinstance(imp, ast.ImportFrom) and imp.module.endswith(".stage"), script
        assert [a.name for a in imp.names] == [f"run_{rule}"], script
        assert isinstance(call, ast.Expr) and ast.unparse(call.value) == f"run_{rule}(snakemake)", script
        assert callable(getattr(importlib.import_module(imp.module), f"run_{rule}"))


def test_a_section_is_its_dict_for_snakemake_and_its_model_for_the_job():
    model = TerrainConfig(block_rows=64)
    section = Section(model)
    assert section == model.model_dump(mode="json") and repr(section) == repr(dict(section))  # params trigger
    back = pickle.loads(pickle.dumps(section))                  # how Snakemake hands it to the script
    assert back.model == model and typed(back, TerrainConfig) is back.model
    assert typed(model, TerrainConfig) is model
    assert typed({"block_rows": 64}, TerrainConfig) == model and typed(None, TerrainConfig) == TerrainConfig()
    with pytest.raises(ValueError, match="block_rows"):
        typed({"block_rows": 0}, TerrainConfig)


def test_no_stage_validates_its_config_again():
    hits = [f"{p.relative_to(REPO)}:{i}" for p in (REPO / "landsafe").rglob("*.py")
            if p.name not in ("config.py", "schema.py") and p.parent.name != "bench"
            for i, line in enumerate(p.read_text().splitlines(), 1) if "Config.model_validate" in line]
    assert hits == []
