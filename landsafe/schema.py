"""Building blocks of the configuration schema.

Every configuration key is declared once, in a pydantic model, with its default, its unit and
a description; the JSON Schema in ``workflow/schemas/config.schema.json`` is generated from
these models (``python -m landsafe.config --schema``), so defaults live in one place.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field


class StrictModel(BaseModel):
    """Base of every config section: unknown keys are rejected, defaults are validated."""

    model_config = ConfigDict(extra="forbid", validate_default=True, frozen=True)


def field(default: Any = ..., *, unit: str, description: str, **constraints: Any) -> Any:
    """A model field that carries its physical unit and description into the JSON Schema.

    ``unit`` is a UDUNITS-style string (``"m s-1"``, ``"deg"``, ``"1"`` for dimensionless);
    ``constraints`` are pydantic's (``gt``, ``ge``, ``le``, ``min_length`` ...).
    """
    extra = {"unit": unit}
    if callable(default):  # a model class or factory: each config gets its own instance
        return Field(default_factory=default, description=description,
                     json_schema_extra=extra, **constraints)
    return Field(default, description=description, json_schema_extra=extra, **constraints)


class Section(dict):
    """A validated config section handed to a Snakemake job (a rule's ``params``).

    It is the section's plain dict, so Snakemake sees the same param (it reruns a job when a
    param's repr changes) and the job's pickle stays a dict, and it carries the typed model
    (``.model``) validated once in the Snakefile, so no job validates its config again.
    ``exclude``: keys the job never reads, left out of the dict so that editing them reruns
    nothing (``assessment.sites`` only chooses the targets).
    """

    def __init__(self, model: StrictModel, exclude: frozenset[str] = frozenset()):
        super().__init__(model.model_dump(mode="json", exclude=set(exclude) or None))
        self.model = model


def typed(value: Any, model: type[StrictModel]) -> Any:
    """``value`` as a ``model`` instance: a :class:`Section`'s model or an instance as it is; a
    plain dict (a notebook, a test) is validated here, once."""
    if isinstance(value, Section):
        value = value.model
    if isinstance(value, model):
        return value
    return model.model_validate(dict(value or {}))


def read_yaml_mapping(path: str | Path, what: str, *, empty_ok: bool = False) -> dict:
    """The top-level mapping of a YAML file (a config, a lander spec); a ValueError naming ``what``
    and the file when it cannot be read, is no YAML or holds no mapping (``empty_ok``: {})."""
    import yaml

    try:
        data = yaml.safe_load(Path(path).read_text())
    except OSError as exc:
        raise ValueError(f"{what} {path}: cannot read file ({exc})") from exc
    except yaml.YAMLError as exc:
        raise ValueError(f"{what} {path}: invalid YAML ({exc})") from exc
    if data is None and empty_ok:
        return {}
    if not isinstance(data, dict):
        raise ValueError(f"{what} {path}: top level must be a mapping, got {type(data).__name__}")
    return data
