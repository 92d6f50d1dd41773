"""MkDocs hook: the configuration reference page, generated from the pydantic models at build time.

Every key of ``landsafe.config.Config`` (the case-study config) and of
``landsafe.lander.spec.LanderSpec`` (a lander file) is declared once, with its default, unit and
description (``landsafe.schema.field``); this hook walks those models and emits
``configuration.md``, so the page cannot drift from the code. Nothing here is written by hand
but the page's short introduction.
"""

from __future__ import annotations

import html
import json
import re
import types
import typing
from typing import Any

from mkdocs.structure.files import File

PAGE = "configuration.md"

INTRO = """# Configuration reference

Generated at build time from the pydantic models (`docs/hooks/config_reference.py`): every key
with its type, unit (UDUNITS-style; `1` = dimensionless), default, constraints and description.
The same models generate the JSON Schema `workflow/schemas/config.schema.json`
(`python -m landsafe.config --schema`) and validate a config before any job runs
(`python -m landsafe.config config/my-study.yaml`). A `--configfile` replaces
`config/config.yaml` as a whole (no merge); keys left out take the defaults below.

Paths: `a.b` is key `b` of section `a`; `sites.<name>` a site of your choosing;
`analysis_groups[]` an item of that list. "required" marks a key without a default.

Sections: {toc}
"""

LANDER_INTRO = """
## Lander specification files (`config/landers/*.yaml`)

A lander file is validated by `landsafe.lander.spec.LanderSpec` (`load_lander_spec`), not by
the case-study config; `landers.<name>` in the config points to one. SI units throughout,
angles in degrees at this edge (docs: [Lander model](lander.md)).
"""


def _models_in(annotation: Any, base: type) -> list[tuple[str, type]]:
    """The models an annotation holds, each with the path suffix it adds (``[]`` a list item,
    ``.<name>`` a dict value)."""
    if isinstance(annotation, type) and issubclass(annotation, base):
        return [("", annotation)]
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin in (list, tuple, set):
        return [("[]" + s, m) for a in args for s, m in _models_in(a, base)]
    if origin is dict and len(args) == 2:
        return [(".<name>" + s, m) for s, m in _models_in(args[1], base)]
    if origin in (typing.Union, types.UnionType) or origin is typing.Annotated:
        return [pair for a in args for pair in _models_in(a, base)]
    return []


def _type_name(annotation: Any) -> str:
    text = annotation.__name__ if isinstance(annotation, type) else str(annotation)
    # module paths off: typing.Literal -> Literal, landsafe.x.y.Model -> Model
    return re.sub(r"\b(?:[a-z_][a-z0-9_]*\.)+([A-Za-z_]\w*)", r"\1", text)


def _default(info, base: type) -> str:
    if info.is_required():
        return "required"
    if info.default_factory is not None:
        value = info.default_factory()
    else:
        value = info.default
    if isinstance(value, base):
        return "(section)"
    if hasattr(value, "model_dump"):
        value = value.model_dump(mode="json")
    try:
        text = json.dumps(value, default=str)
    except TypeError:
        text = repr(value)
    return text


_CONSTRAINTS = {"gt": ">", "ge": ">=", "lt": "<", "le": "<=", "min_length": "min length", "max_length": "max length",
                "multiple_of": "multiple of"}


def _constraints(info) -> str:
    found = []
    for meta in info.metadata:
        for attr, label in _CONSTRAINTS.items():
            value = getattr(meta, attr, None)
            if value is not None:
                found.append(f"{label} {value}")
    return ", ".join(found)


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _code(text: str) -> str:
    """Inline code inside a table cell: raw HTML, so that a `|` (str | None) does not split the
    cell and shows without the backslash Markdown code spans keep."""
    return "<code>" + html.escape(str(text)).replace("|", "&#124;") + "</code>"


def _sections(root: type, base: type, prefix: str = "") -> list[tuple[str, type]]:
    """(path, model) for the root and every nested model, depth first.

    Sibling fields of the same choice of models (the six GNC conditions, each one of three
    dispersion families) share one entry per model, under ``<a | b | ...>``."""
    out = [(prefix, root)]
    siblings: dict[tuple, list[str]] = {}
    for name, info in root.model_fields.items():
        found = tuple(_models_in(info.annotation, base))
        if len(found) > 1:
            siblings.setdefault(found, []).append(name)
    done = set()
    for name, info in root.model_fields.items():
        found = tuple(_models_in(info.annotation, base))
        key = siblings.get(found, [name]) if len(found) > 1 else [name]
        if tuple(key) in done:
            continue
        done.add(tuple(key))
        shown = key[0] if len(key) == 1 else "<" + " | ".join(key) + ">"
        for suffix, model in found:
            out += _sections(model, base, f"{prefix}.{shown}{suffix}" if prefix else f"{shown}{suffix}")
    return out


def _table(path: str, model: type, base: type, level: str, alternative: bool = False) -> str:
    title = (f"`{path}`" if path else "top level") + (f" ({model.__name__})" if alternative else "")
    doc = (model.__doc__ or "").strip().splitlines()
    lines = [f"{level} {title}", "", f"Model `{model.__module__}.{model.__name__}`"
             + (f": {doc[0]}" if doc else ""), "",
             "| key | type | unit | default | constraints | description |",
             "|---|---|---|---|---|---|"]
    for name, info in model.model_fields.items():
        unit = (info.json_schema_extra or {}).get("unit", "") if isinstance(info.json_schema_extra, dict) else ""
        key = f"{path}.{name}" if path else name
        default = _default(info, base)
        if len(default) > 120:
            default = default[:117] + "..."
        cells = (_code(key), _code(_type_name(info.annotation)), _code(unit) if unit else "",
                 _code(default) if default not in ("required", "(section)") else default,
                 _cell(_constraints(info)), _cell(info.description or ""))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def render() -> str:
    """The whole configuration reference page (Markdown)."""
    from landsafe.config import Config
    from landsafe.lander.spec import LanderSpec
    from landsafe.schema import StrictModel

    sections = _sections(Config, StrictModel)
    toc = ", ".join(f"`{p}`" for p, _ in sections if p and "." not in p.replace(".<name>", "").replace("[]", ""))
    body = [INTRO.format(toc=toc)]
    shared = {p for p in (q for q, _ in sections) if sum(q2 == p for q2, _ in sections) > 1}
    body += [_table(p, m, StrictModel, "##", p in shared) for p, m in sections]
    body.append(LANDER_INTRO)
    body += [_table(p, m, StrictModel, "###") for p, m in _sections(LanderSpec, StrictModel)]
    return "\n".join(body)


def on_files(files, config):
    """Add the generated page to the site's files (mkdocs event)."""
    files.append(File.generated(config, PAGE, content=render()))
    return files
