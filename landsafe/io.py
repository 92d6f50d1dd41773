"""Writers that enforce the result-file conventions (README, "Results").

* netCDF (campaigns, time series): CF ``units`` and ``long_name`` on every variable and
  coordinate, provenance in the global attributes.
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


def write_netcdf(ds, path: str | Path, provenance: Mapping[str, Any]) -> None:
    """Write an xarray Dataset after checking the CF attributes of every variable.

    ``long_name`` is required everywhere; ``units`` is required except on flag variables
    (``flag_meanings`` set) and string variables.
    """
    for name, var in {**ds.data_vars, **ds.coords}.items():
        if "long_name" not in var.attrs:
            raise ValueError(f"netCDF variable {name!r} has no 'long_name' attribute ({path})")
        needs_units = "flag_meanings" not in var.attrs and var.dtype.kind not in "OSU"
        if needs_units and "units" not in var.attrs:
            raise ValueError(f"netCDF variable {name!r} has no 'units' attribute ({path})")
    out = ds.copy()
    out.attrs = {**ds.attrs, **dict(provenance)}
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


__all__: Sequence[str] = ["atomic_output", "write_json", "write_netcdf", "write_table", "read_table"]
