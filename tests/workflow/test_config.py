"""The config schema: defaults, unknown keys, bad values named by their key path."""

from pathlib import Path

import pytest
import yaml

from landsafe.config import ConfigError, Config, config_dict, json_schema, load_config, SCHEMA_PATH

REPO = Path(__file__).resolve().parents[2]
SHIPPED = sorted(p for p in (REPO / "config").glob("*.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_configs_are_valid(path):
    config = load_config(path, base_dir=REPO)
    assert config.run.case_study


def test_empty_config_takes_every_default():
    config = config_dict(load_config({}, check_landers=False))
    assert config == config_dict(Config())
    assert config["run"]["seed"] >= 0


def _error(source) -> str:
    with pytest.raises(ConfigError) as info:
        load_config(source, check_landers=False)
    return str(info.value)


def test_misspelt_key_is_named():
    message = _error({"sampling": {"n_sampels": 10}})
    assert "sampling.n_sampels" in message and "unknown key" in message


def test_negative_sample_count_is_named_with_its_value():
    message = _error({"sampling": {"n_samples": -5}})
    assert "sampling.n_samples" in message and "-5" in message


def test_wrong_type_is_named():
    message = _error({"run": {"seed": "seven"}})
    assert "run.seed" in message and "seven" in message


def test_unknown_top_level_section_is_rejected():
    assert "gnc_dispersion" in _error({"gnc_dispersion": {}})


def test_missing_lander_file_is_named(tmp_path):
    with pytest.raises(ConfigError, match="landers.RLL"):
        load_config({"landers": {"RLL": "nowhere.yaml"}}, base_dir=tmp_path)


def test_lander_name_must_match_its_key(tmp_path):
    with pytest.raises(ConfigError, match="describes lander 'LEM-4C'"):
        load_config({"landers": {"RLL": str(REPO / "config/landers/lem4c.yaml")}}, base_dir=tmp_path)


def test_yaml_file_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"run": {"seed": -1}}))
    with pytest.raises(ConfigError, match="bad.yaml"):
        load_config(bad, check_landers=False)


def test_every_key_has_unit_and_description():
    schema = json_schema()
    missing = []

    def visit(node, path):
        for name, prop in node.get("properties", {}).items():
            if "unit" not in prop or not prop.get("description"):
                missing.append(f"{path}{name}")
        for name, sub in node.get("$defs", {}).items():
            visit(sub, f"{name}.")

    visit(schema, "")
    assert not missing, f"config keys without unit or description: {missing}"


def test_shipped_json_schema_is_up_to_date():
    import json

    assert json.loads(SCHEMA_PATH.read_text()) == json_schema(), (
        "regenerate: python -m landsafe.config --schema > workflow/schemas/config.schema.json")
