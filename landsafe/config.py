"""The landsafe configuration: one validated tree of stage sections.

``load_config`` turns a YAML file or a Snakemake ``config`` dict into a :class:`Config`,
filling every default and rejecting unknown keys; a :class:`ConfigError` names the key path and
the offending value. The JSON Schema shipped in ``workflow/schemas/config.schema.json`` is
generated from these models: ``python -m landsafe.config --schema``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from pydantic import ValidationError, model_validator

from landsafe.assessment.config import AssessmentConfig
from landsafe.campaigns.config import AnalysisGroup, SamplingConfig
from landsafe.dispersion.config import DispersionConfig
from landsafe.schema import StrictModel, field, read_yaml_mapping
from landsafe.stats.config import GncConfig, StatisticsConfig
from landsafe.terrain.config import SiteConfig, TerrainConfig
from landsafe.touchdown.config import TouchdownConfig, ValidationConfig

SCHEMA_PATH = Path(__file__).resolve().parent.parent / "workflow" / "schemas" / "config.schema.json"


class ConfigError(ValueError):
    """An invalid configuration; the message lists every offending key path and value."""


class RunConfig(StrictModel):
    """Identity of the case study and the root of all randomness."""

    case_study: str = field("default", unit="1", description="Name of the case study, written into every result's provenance.",
                            min_length=1)
    seed: int = field(20260101, unit="1", description="Root seed; sample i of case c depends only on (seed, c, i).", ge=0)


class Config(StrictModel):
    """The whole configuration of a landsafe case study."""

    run: RunConfig = field(RunConfig, unit="1", description="Case-study identity and seed.")
    landers: dict[str, str] = field(
        lambda: {"LEM-4C": "config/landers/lem4c.yaml", "RLL": "config/landers/rll.yaml",
                 "LEM-3C": "config/landers/lem3c.yaml", "LEM-4IT": "config/landers/lem4it.yaml"},
        unit="1", description="Lander name -> lander specification file (relative to the workflow directory).")
    touchdown: TouchdownConfig = field(TouchdownConfig, unit="1", description="Touchdown simulation settings (ch. 3).")
    validation: ValidationConfig = field(ValidationConfig, unit="1", description="LEM-4C drop-test validation (ch. 4-5).")
    sampling: SamplingConfig = field(SamplingConfig, unit="1", description="Sampling shell (6.2).")
    gnc: GncConfig = field(GncConfig, unit="1", description="GNC touchdown dispersions, post-processing only (Table 6-1).")
    analysis_groups: list[AnalysisGroup] = field(list, unit="1", description="Campaign groups: one case per slope (6.2, 6.4).")
    statistics: StatisticsConfig = field(StatisticsConfig, unit="1", description="Post-processing statistics (6.3).")
    sites: dict[str, SiteConfig] = field(dict, unit="1", description="Landing sites by name (ch. 7, 8.1).")
    terrain: TerrainConfig = field(TerrainConfig, unit="1", description="Slope and roughness estimation (7.2).")
    dispersion: DispersionConfig = field(DispersionConfig, unit="1", description="Landing dispersion and HDA (8.3).")
    assessment: AssessmentConfig = field(AssessmentConfig, unit="1", description="Failure maps and safety (8.2, 8.4).")

    @model_validator(mode="after")
    def _landers_known(self) -> "Config":
        for i, group in enumerate(self.analysis_groups):
            lander = getattr(group, "lander", None)
            if lander is not None and lander not in self.landers:
                raise ValueError(f"analysis_groups.{i}.lander: unknown lander {lander!r}; "
                                 f"known: {sorted(self.landers)}")
        for section in ("assessment", "terrain"):
            lander = getattr(getattr(self, section), "lander", None)
            if lander is not None and lander not in self.landers:
                raise ValueError(f"{section}.lander: unknown lander {lander!r}; known: {sorted(self.landers)}")
        return self


def _describe(error: dict[str, Any]) -> str:
    path = ".".join(str(part) for part in error["loc"]) or "<root>"
    message = "unknown key" if error["type"] == "extra_forbidden" else error["msg"]
    value = error.get("input")
    shown = json.dumps(value, default=str) if not isinstance(value, dict) else "{...}"
    if len(shown) > 80:
        shown = shown[:77] + "..."
    return f"  config key '{path}': {message} (got {shown})"


def load_config(source: dict | str | Path, base_dir: str | Path | None = None,
                check_landers: bool = True, check_sites: bool = True) -> Config:
    """Validate a configuration (a dict or a YAML path) and return it with defaults filled in.

    ``base_dir`` resolves the relative paths of lander and DTM files (default: the current
    directory, which is the workflow directory under Snakemake). ``check_landers`` also validates
    every lander file; ``check_sites`` reads every site's DTM header (no pixels) and refuses a
    landing zone that leaves it or a landing dispersion far larger than it
    (``landsafe.terrain.extent``).
    """
    origin = "config"
    if not isinstance(source, dict):
        origin = str(source)
        try:
            source = read_yaml_mapping(source, "config file", empty_ok=True)
        except ValueError as exc:
            raise ConfigError(str(exc)) from exc
    try:
        config = Config.model_validate(source)
    except ValidationError as exc:
        lines = "\n".join(_describe(e) for e in exc.errors())
        raise ConfigError(f"invalid {origin}:\n{lines}") from None
    if check_landers:
        _check_lander_files(config, Path(base_dir) if base_dir else Path.cwd())
    if check_sites:
        _check_sites(config, Path(base_dir) if base_dir else Path.cwd())
    return config


def _check_sites(config: Config, base_dir: Path) -> None:
    from landsafe.terrain.extent import check_site

    for name, site in config.sites.items():
        if site.dtm is not None:
            file = Path(site.dtm) if Path(site.dtm).is_absolute() else base_dir / site.dtm
            if not file.is_file():
                raise ConfigError(f"config key 'sites.{name}.dtm': DTM file {file} does not exist")
        try:
            check_site(name, site, config.dispersion, base_dir)
        except ValueError as exc:
            raise ConfigError(str(exc)) from None


def _check_lander_files(config: Config, base_dir: Path) -> None:
    from landsafe.lander import load_lander_spec

    for name, path in config.landers.items():
        file = Path(path) if Path(path).is_absolute() else base_dir / path
        if not file.is_file():
            raise ConfigError(f"config key 'landers.{name}': lander file {file} does not exist")
        try:
            spec = load_lander_spec(file)
        except ValueError as exc:
            raise ConfigError(f"config key 'landers.{name}': {exc}") from None
        if spec.name != name:
            raise ConfigError(f"config key 'landers.{name}': {file} describes lander {spec.name!r}, not {name!r}")


def config_dict(config: Config) -> dict[str, Any]:
    """The plain, JSON-compatible dict Snakemake rules and provenance hashes work with."""
    return config.model_dump(mode="json")


def json_schema() -> dict[str, Any]:
    """The JSON Schema of :class:`Config` (units and descriptions included)."""
    schema = Config.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return schema


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m landsafe.config", description=__doc__)
    parser.add_argument("configfile", nargs="*", help="YAML config files to validate")
    parser.add_argument("--schema", action="store_true", help="print the JSON Schema")
    args = parser.parse_args(argv)
    if args.schema:
        json.dump(json_schema(), sys.stdout, indent=2)
        sys.stdout.write("\n")
    for path in args.configfile:
        try:
            load_config(path)
        except ConfigError as exc:
            print(exc, file=sys.stderr)
            return 1
        print(f"{path}: valid")
    return 0


if __name__ == "__main__":
    sys.exit(main())
