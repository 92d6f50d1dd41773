"""Writers that enforce the result-file conventions (README, "Results").

* netCDF (campaigns, time series): CF-1.10 in full (:func:`write_netcdf`): ``units`` and
  ``long_name`` on every variable and coordinate, standard names from the CF table only, flag
  variables, the global attributes of CF 2.6.2 and the provenance.
* GeoTIFF: written by the raster layer, ``landsafe.raster`` (which builds on
  :func:`atomic_output`; this module does not import it).
* Tables: CSV (provenance as leading ``#`` comment lines) plus a JSON twin carrying the units.

Every writer is atomic: it writes a temporary file in the target folder and renames it on
success, so an interrupted job never leaves a file that looks complete.
"""

from __future__ import annotations

import contextlib
import csv
import json
import math
import os
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np


@contextlib.contextmanager
def atomic_output(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it to ``path`` only if the block succeeds."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{target.name}.tmp-{os.getpid()}")
    try:
        yield tmp
        os.replace(tmp, target)
    finally:
        if tmp.exists():
            tmp.unlink()


def _jsonable(value: Any) -> Any:
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None  # JSON has no NaN/inf; null means "not available"
    if isinstance(value, np.ndarray):
        return [_jsonable(v) for v in value.tolist()]
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    return value


def write_json(path: str | Path, obj: Mapping[str, Any], provenance: Mapping[str, Any]) -> None:
    """Atomic JSON with a ``provenance`` key; NaN and inf become null."""
    record = {**_jsonable(dict(obj)), "provenance": _jsonable(dict(provenance))}
    with atomic_output(path) as tmp:
        tmp.write_text(json.dumps(record, indent=2, sort_keys=False) + "\n")


#: CF-1.10 section 2.6.2: the global attributes every netCDF file carries.
CF_GLOBAL_ATTRIBUTES = ("Conventions", "title", "institution", "source", "history", "references", "comment")
CONVENTIONS = "CF-1.10"
INSTITUTION = "landsafe workflow (open source); no producing institution is recorded"
REFERENCES = ("L. Witte, Touchdown Dynamics and the Probability of Terrain Related Failure of Planetary Landing "
              "Systems - A Contribution to the Landing Safety Assessment Process (doctoral thesis); landsafe "
              "documentation: README.md and docs/*.md of the landsafe repository")
#: standard_name values in use, each from the CF standard name table (version 83 and later);
#: any other quantity is described by its long_name only.
CF_STANDARD_NAMES = frozenset({"realization"})


def cf_history(provenance: Mapping[str, Any]) -> str:
    """The ``history`` attribute: the provenance of the file as a statement, no timestamp (the
    same config and seed give the same file, byte for byte)."""
    scope = provenance.get("config_hash_scope", "the whole config")
    return (f"written by landsafe {provenance.get('landsafe_version', '?')} (landsafe.io.write_netcdf) from the "
            f"config with sha256 {provenance.get('config_hash', '?')} (scope: {scope}), case study "
            f"{provenance.get('case_study', '?')!r}, seed {provenance.get('seed', '?')}; no timestamp is recorded, "
            f"the config and the seed determine the content")


def _check_cf_variable(name: str, var, path) -> None:
    """CF rules of one variable (long_name, units, standard_name, flags); ValueError naming it."""
    where = f"netCDF variable {name!r} ({path})"
    attrs = var.attrs
    if "long_name" not in attrs:
        raise ValueError(f"{where} has no 'long_name' attribute")
    is_flag = "flag_values" in attrs or "flag_meanings" in attrs
    is_text = var.dtype.kind in "OSU"
    if is_text and "units" in attrs:
        raise ValueError(f"{where}: a string variable takes no 'units' attribute")
    if not is_flag and not is_text and "units" not in attrs:
        raise ValueError(f"{where} has no 'units' attribute")
    if "standard_name" in attrs and attrs["standard_name"] not in CF_STANDARD_NAMES:
        raise ValueError(f"{where}: standard_name {attrs['standard_name']!r} is not one of the CF table's names in "
                         f"use {sorted(CF_STANDARD_NAMES)}; describe the quantity by long_name only")
    if is_flag:
        values, meanings = attrs.get("flag_values"), attrs.get("flag_meanings")
        if values is None or meanings is None:
            raise ValueError(f"{where}: a flag variable needs both flag_values and flag_meanings")
        values = np.asarray(values)
        if values.dtype != var.dtype or values.size != len(str(meanings).split()):
            raise ValueError(f"{where}: flag_values {values.tolist()} ({values.dtype}) must have the variable's "
                             f"type {var.dtype} and one value per flag_meanings word {str(meanings).split()}")


def write_netcdf(ds, path: str | Path, provenance: Mapping[str, Any], *, title: str | None = None,
                 source: str | None = None, comment: str | None = None) -> None:
    """Write an xarray Dataset as CF-1.10 after checking the CF attributes of every variable.

    Variables: ``long_name`` everywhere; ``units`` (UDUNITS strings) except on flag variables
    (``flag_values`` / ``flag_meanings``, both, values of the variable's type) and string
    variables (which take none); ``standard_name`` only from :data:`CF_STANDARD_NAMES`. Strings
    are written as character arrays (classic-model readers and CF checkers read them), and
    coordinate variables carry no ``_FillValue`` (CF 5: they hold no missing values).
    Global attributes (CF 2.6.2): ``Conventions``, ``title`` (``title`` or the Dataset's own,
    required), ``institution``, ``source`` (default: landsafe and its version), ``history`` (the
    provenance as a statement, :func:`cf_history`), ``references``, ``comment``, then the
    provenance attributes themselves.
    """
    for name, var in {**ds.data_vars, **ds.coords}.items():
        _check_cf_variable(name, var, path)
    title = title or ds.attrs.get("title")
    if not title:
        raise ValueError(f"netCDF file {path}: no title given (CF 2.6.2)")
    out = ds.copy()
    cf = {
        "Conventions": CONVENTIONS,
        "title": title,
        "institution": INSTITUTION,
        "source": source or ds.attrs.get("source") or f"landsafe {provenance.get('landsafe_version', '?')}",
        "history": cf_history(provenance),
        "references": REFERENCES,
        "comment": comment or ds.attrs.get("comment") or (
            "SI units (UDUNITS strings), angles in rad; the provenance attributes (config_hash, *_version, seed, "
            "case_study) identify the inputs"),
    }
    out.attrs = {**cf, **{k: v for k, v in ds.attrs.items() if k not in cf}, **dict(provenance)}
    for name, var in out.variables.items():
        if var.dtype.kind in "OSU":
            var.encoding["dtype"] = "S1"
        if name in out.coords:
            var.encoding["_FillValue"] = None
    with atomic_output(path) as tmp:
        out.to_netcdf(tmp, engine="netcdf4", format="NETCDF4")


def write_table(csv_path: str | Path, rows, *, units: Mapping[str, str], provenance: Mapping[str, Any],
                descriptions: Mapping[str, str] | None = None) -> None:
    """CSV plus a JSON twin (same stem) with the unit and description of every column.

    ``rows`` is a list of dicts or a pandas DataFrame; every column needs a unit ("1" if none).
    """
    if hasattr(rows, "to_dict"):
        rows = rows.to_dict(orient="records")
    rows = [dict(r) for r in rows]
    columns: list[str] = list(dict.fromkeys(k for r in rows for k in r)) if rows else list(units)
    missing = [c for c in columns if c not in units]
    if missing:
        raise ValueError(f"table {csv_path}: no unit given for column(s) {missing}")
    descriptions = dict(descriptions or {})
    csv_path = Path(csv_path)
    with atomic_output(csv_path) as tmp:
        with tmp.open("w", newline="") as fh:
            for key, value in provenance.items():
                fh.write(f"# {key}: {value}\n")
            writer = csv.DictWriter(fh, fieldnames=columns, lineterminator="\n")
            writer.writeheader()
            writer.writerows(rows)
    twin = {
        "columns": {c: {"unit": units[c], "description": descriptions.get(c, "")} for c in columns},
        "rows": rows,
    }
    write_json(csv_path.with_suffix(".json"), twin, provenance)


def read_table(csv_path: str | Path) -> list[dict[str, str]]:
    """Rows of a table written by :func:`write_table` (provenance comment lines skipped)."""
    with Path(csv_path).open(newline="") as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


__all__: Sequence[str] = ["atomic_output", "write_json", "write_netcdf", "write_table", "read_table", "cf_history",
                          "CF_GLOBAL_ATTRIBUTES", "CF_STANDARD_NAMES"]
