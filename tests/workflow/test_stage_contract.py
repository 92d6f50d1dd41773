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


#: A param is one of these: a typed section, or a per-wildcard typed section from a targets module.
TYPED_PARAM = re.compile(r"Section\(CONFIG\.\w+(, exclude=\{[^}]*\})?\)"
                         r"|partial\(\w+_files\.\w+_params, CONFIG\)"
                         r"|lambda wildcards: \w+_files\.\w+\(CONFIG, wildcards\.\w+\)")
#: Plain config values still passed on purpose: the run-wide seed, a scalar, not a section.
PLAIN_PARAMS = {"seed": 'config["run"]["seed"]'}


def _rule_params() -> dict[str, dict[str, str]]:
    """rule -> {param: its source text}, from the ``params:`` blocks of workflow/rules/*.smk."""
    out = {}
    for smk in (REPO / "workflow" / "rules").glob("*.smk"):
        for rule, body in re.findall(r"^rule (\w+):\n(.*?)(?=^rule |\Z)", smk.read_text(), re.M | re.S):
            block = re.search(r"^    params:\n((?:        .*\n)+)", body, re.M)
            if block:
                out[rule] = dict(re.findall(r"^        (\w+)=(.*),$", block.group(1), re.M))
    return out


def test_every_rule_param_is_a_typed_section():
    params = _rule_params()
    assert {"failure_maps", "safety", "dispersion"} <= set(params)
    plain = {f"{rule}.{name}": text for rule, p in params.items() for name, text in p.items()
             if not TYPED_PARAM.fullmatch(text) and PLAIN_PARAMS.get(name) != text}
    assert plain == {}
    assert params["failure_maps"] == {"assessment": 'Section(CONFIG.assessment, exclude={"sites"})',
                                      "landing_zone": "partial(terrain_files.landing_zone_params, CONFIG)"}
    assert params["dispersion"]["landing_zone"] == "partial(terrain_files.landing_zone_params, CONFIG)"


def test_a_section_leaves_out_the_keys_no_job_reads():
    from landsafe.assessment.config import AssessmentConfig

    model = AssessmentConfig(sites=["a"], plot_dpi=72)
    section = Section(model, exclude={"sites"})
    assert "sites" not in section and section["plot_dpi"] == 72
    assert dict(section) == {k: v for k, v in model.model_dump(mode="json").items() if k != "sites"}
    assert typed(pickle.loads(pickle.dumps(section)), AssessmentConfig) == model


def test_the_assessment_stage_takes_its_typed_sections():
    """run_failure_maps / run_safety read their settings from the typed sections (no plain keys)."""
    source = (REPO / "landsafe" / "assessment" / "stage.py").read_text()
    reads = set(re.findall(r"job\.params\.(\w+)", source))
    assert reads == {"assessment", "landing_zone"}
    assert "typed(job.params.assessment, AssessmentConfig)" in source
    assert "typed(job.params.landing_zone, LandingZoneConfig)" in source
