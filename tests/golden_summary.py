"""A value summary of every result file of a run, compared against a committed golden file.

The golden file (``tests/data/ci_case_study_golden.json``) holds, per output of the CI case study
(``config/ci.yaml``, the run of ``tests/workflow``'s end-to-end test), the values of each array
or column as a hash at a stated tolerance plus its shape, NaN count and min / max / sum. A
deliberate change of results regenerates it (and the diff of the JSON names every output that
moved):

    python tests/golden_summary.py --regenerate            # runs the CI case study (a few minutes)
    python tests/golden_summary.py --results DIR/results   # summarises an existing run

Tolerance: a float array is quantised to ``SIGNIFICANT`` significant digits of its largest
magnitude (``round(x * 10**(SIGNIFICANT - 1 - floor(log10 max|x|)))``) before hashing, so two
runs agree when they agree to that absolute resolution; ints, strings and flags hash exactly.
What is compared is what ``workflow_helpers.result_differences`` compares: netCDF data
variables and coordinates (not attributes), GeoTIFF band 1 (plus shape, transform, nodata and
CRS), CSV rows below the ``#`` provenance header, JSON without its ``provenance`` key. Figures
and HTML are not compared.
"""

from __future__ import annotations

import argparse
import hashlib
import io
import json
import math
import sys
from pathlib import Path

import numpy as np

SIGNIFICANT = 10
GOLDEN = Path(__file__).resolve().parent / "data" / "ci_case_study_golden.json"
SUFFIXES = {".nc", ".tif", ".csv", ".json"}


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()[:20]


def array_summary(values) -> dict:
    """Shape, dtype kind, NaN count, min / max / sum and a hash of ``values`` at ``SIGNIFICANT`` digits."""
    a = np.asarray(values)
    out = {"shape": list(a.shape), "kind": a.dtype.kind}
    if a.dtype.kind in "fc":
        a = a.astype(np.float64)
        finite = np.isfinite(a)
        out["nan"] = int(np.isnan(a).sum())
        out["inf"] = int((np.isinf(a)).sum())
        valid = a[finite]
        peak = float(np.max(np.abs(valid))) if valid.size else 0.0
        scale = 10.0 ** (SIGNIFICANT - 1 - math.floor(math.log10(peak))) if peak > 0 else 1.0
        q = np.where(finite, np.round(np.where(finite, a, 0.0) * scale), 0.0).astype(np.int64)
        marks = np.where(np.isnan(a), 1, np.where(np.isposinf(a), 2, np.where(np.isneginf(a), 3, 0))).astype(np.int8)
        out["hash"] = _digest(q.tobytes() + marks.tobytes())
        if valid.size:
            out.update(min=float(valid.min()), max=float(valid.max()), sum=float(valid.sum()))
    elif a.dtype.kind in "iub":
        a64 = a.astype(np.int64)
        out["hash"] = _digest(a64.tobytes())
        if a64.size:
            out.update(min=int(a64.min()), max=int(a64.max()), sum=int(a64.sum()))
    else:
        out["hash"] = _digest("\x1f".join(map(str, a.ravel().tolist())).encode())
    return out


def _round_leaves(obj):
    if isinstance(obj, float):
        return float(f"{obj:.{SIGNIFICANT}g}") if math.isfinite(obj) else str(obj)
    if isinstance(obj, dict):
        return {k: _round_leaves(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_round_leaves(v) for v in obj]
    return obj


def _netcdf(path: Path) -> dict:
    import xarray as xr

    with xr.open_dataset(path) as ds:
        ds = ds.load()
        return {f"{'coord' if name in ds.coords else 'var'}:{name}": array_summary(var.values)
                for name, var in sorted({**ds.coords, **ds.data_vars}.items())}


def _geotiff(path: Path) -> dict:
    import rasterio

    with rasterio.open(path) as src:
        return {"band1": array_summary(src.read(1)), "transform": list(src.transform)[:6],
                "nodata": None if src.nodata is None else str(src.nodata), "dtype": src.dtypes[0],
                "crs_wkt": src.crs.to_wkt() if src.crs else None}


def _csv(path: Path) -> dict:
    import pandas as pd

    text = "\n".join(ln for ln in path.read_text().splitlines() if not ln.startswith("#"))
    if not text.strip():
        return {"rows": 0}
    frame = pd.read_csv(io.StringIO(text), keep_default_na=False, dtype=str)
    out = {"rows": int(len(frame)), "columns": list(frame.columns)}
    for name in frame.columns:
        column = frame[name]
        numeric = pd.to_numeric(column.replace({"": "nan"}), errors="coerce")
        if numeric.notna().sum() == (column != "").sum() and (column != "").any():
            out[f"col:{name}"] = array_summary(numeric.to_numpy(dtype=float))
        else:
            out[f"col:{name}"] = array_summary(column.to_numpy(dtype=str))
    return out


def _json(path: Path) -> dict:
    doc = json.loads(path.read_text())
    doc.pop("provenance", None)
    return {f"key:{k}": _digest(json.dumps(_round_leaves(v), sort_keys=True).encode()) for k, v in sorted(doc.items())}


def summarise(results: Path) -> dict:
    """``{relative path: summary}`` of every compared file under ``results``."""
    readers = {".nc": _netcdf, ".tif": _geotiff, ".csv": _csv, ".json": _json}
    files = sorted(p for p in results.rglob("*") if p.is_file() and p.suffix in SUFFIXES)
    return {str(p.relative_to(results)): readers[p.suffix](p) for p in files}


def differences(golden: dict, current: dict, rel: float = 10.0 ** -(SIGNIFICANT - 1)) -> list[str]:
    """Human-readable differences: files on one side only, and every entry that moved."""
    from rasterio.crs import CRS

    out = [f"only in the golden file: {k}" for k in sorted(set(golden) - set(current))]
    out += [f"new output (not in the golden file): {k}" for k in sorted(set(current) - set(golden))]
    for name in sorted(set(golden) & set(current)):
        g, c = golden[name], current[name]
        for key in sorted(set(g) | set(c)):
            gv, cv = g.get(key), c.get(key)
            if key == "crs_wkt" and gv and cv:
                if CRS.from_wkt(gv) != CRS.from_wkt(cv):
                    out.append(f"{name} {key}: CRS differs")
            elif key == "transform" and gv and cv:
                if not np.allclose(gv, cv, rtol=rel, atol=0.0):
                    out.append(f"{name} transform: {gv} -> {cv}")
            elif gv != cv:
                out.append(f"{name} {key}: {gv} -> {cv}")
    return out


def _run_ci_case_study() -> Path:
    import tempfile

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from workflow_helpers import copy_workflow, run_snakemake

    workdir = copy_workflow(Path(tempfile.mkdtemp(prefix="landsafe-golden-")) / "wf")
    run_snakemake(workdir, "--cores", "2", "--configfile", "config/ci.yaml")
    return workdir / "results"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--regenerate", action="store_true", help="run the CI case study and write the golden file")
    group.add_argument("--results", type=Path, help="summarise an existing results/ folder")
    parser.add_argument("--out", type=Path, default=GOLDEN, help=f"golden file to write (default {GOLDEN})")
    args = parser.parse_args(argv)
    results = _run_ci_case_study() if args.regenerate else args.results
    summary = summarise(results)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"significant_digits": SIGNIFICANT, "config": "config/ci.yaml",
                                    "outputs": summary}, indent=1, sort_keys=True) + "\n")
    print(f"{args.out}: {len(summary)} outputs from {results}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
