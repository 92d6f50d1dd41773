"""Helpers for tests that run Snakemake on a disposable copy of the workflow."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SHARED_DATA = REPO.parent / "shared" / "data"
_COPIED = ("Snakefile", "workflow", "scripts", "config", "envs")
def copy_workflow(dest: Path) -> Path:
    """Copy what a workflow run needs (not results, logs or .snakemake) into ``dest``."""
    dest.mkdir(parents=True, exist_ok=True)
    for name in _COPIED:
        src = REPO / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("__pycache__"))
        elif src.exists():
            shutil.copy2(src, dest / name)
    return dest


def run_snakemake(workdir: Path, *args: str, check: bool = True, timeout: float = 1500) -> subprocess.CompletedProcess:
    """Run snakemake in ``workdir`` with this interpreter; output captured as text."""
    cmd = [sys.executable, "-m", "snakemake", "--directory", str(workdir), "--snakefile",
           str(workdir / "Snakefile"), *args]
    env = {**os.environ, "PYTHONHASHSEED": "0"}
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=timeout, env=env)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed ({proc.returncode}):\n"
                             f"{proc.stdout[-4000:]}\n{proc.stderr[-6000:]}")
    return proc


def result_differences(a: Path, b: Path) -> list[str]:
    """Files under ``a/results`` and ``b/results`` whose values differ (or exist on one side only).

    netCDF: data variables and coordinates (not the provenance attributes, which name the host
    and versions); GeoTIFF: bands; CSV: the rows below the ``#`` provenance header; JSON: all but
    ``provenance``. Figures and HTML are not compared."""
    import json

    import numpy as np

    def files(root):
        return {p.relative_to(root / "results") for p in (root / "results").rglob("*")
                if p.is_file() and p.suffix in {".nc", ".tif", ".csv", ".json"}}

    fa, fb = files(a), files(b)
    diffs = [f"only in one run: {p}" for p in sorted(fa ^ fb)]
    for rel in sorted(fa & fb):
        pa, pb = a / "results" / rel, b / "results" / rel
        if rel.suffix == ".nc":
            import xarray as xr

            with xr.open_dataset(pa) as da, xr.open_dataset(pb) as db:
                if not da.load().drop_attrs().equals(db.load().drop_attrs()):
                    diffs.append(str(rel))
        elif rel.suffix == ".tif":
            import rasterio

            with rasterio.open(pa) as ra, rasterio.open(pb) as rb:
                if not np.array_equal(ra.read(), rb.read(), equal_nan=True):
                    diffs.append(str(rel))
        elif rel.suffix == ".csv":
            rows = [[ln for ln in p.read_text().splitlines() if not ln.startswith("#")] for p in (pa, pb)]
            if rows[0] != rows[1]:
                diffs.append(str(rel))
        else:
            docs = [json.loads(p.read_text()) for p in (pa, pb)]
            for d in docs:
                d.pop("provenance", None)
            if docs[0] != docs[1]:
                diffs.append(str(rel))
    return diffs
