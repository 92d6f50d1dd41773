"""Concatenate the shards of a case into one Dataset (``results/campaigns/{case}.nc``).

Dimension ``sample`` (integer coordinate, CF standard_name ``realization``), one variable per
touchdown condition and per measure, the ``status`` flags; every variable carries ``units``
and ``long_name``. The sampled ranges are stored on the condition variables
(``sampled_lower`` / ``sampled_upper``, SI) because the weights of eq. 6.17 are truncated to
them. The global provenance attributes depend only on what the samples depend on (seed,
sampling ranges and count, lander spec, touchdown settings, the case), never on the shard
size, so the same case gives the same file whatever the sharding.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from landsafe.campaigns.cases import parse_case
from landsafe.campaigns.sampling import CONDITIONS
from landsafe.campaigns.shards import STATUS_FLAGS

__all__ = ["aggregate_shards", "case_provenance_attrs", "status_counts", "file_sha256"]


def aggregate_shards(shards: Sequence[xr.Dataset | str | Path], n_samples: int,
                     ranges_si: Mapping[str, tuple[float, float]]) -> xr.Dataset:
    """One Dataset of samples 0..n-1 from shard Datasets (or netCDF paths); checks completeness."""
    parts = []
    for s in shards:
        if isinstance(s, (str, Path)):
            with xr.open_dataset(s, engine="netcdf4") as ds:
                parts.append(ds.load())
        else:
            parts.append(s)
    if not parts:
        raise ValueError("no shards to aggregate")
    ds = xr.concat(parts, dim="sample", data_vars="all", coords="minimal", compat="override",
                   combine_attrs="drop").sortby("sample")
    for name, var in parts[0].variables.items():  # variable attrs (units, long_name ...) from the shards
        ds[name].attrs = dict(var.attrs)
    got = ds["sample"].values
    expected = np.arange(n_samples)
    if got.size != n_samples or not np.array_equal(got, expected):
        missing = sorted(set(expected.tolist()) - set(got.tolist()))[:10]
        dup = int(got.size - np.unique(got).size)
        raise ValueError(f"shards hold {got.size} samples, expected 0..{n_samples - 1} "
                         f"(missing e.g. {missing}, {dup} duplicates)")
    for k in CONDITIONS:
        lo, hi = ranges_si[k]
        ds[k].attrs.update(sampled_lower=float(lo), sampled_upper=float(hi))
    ds["reason"] = ds["reason"].astype(str).astype(object)
    for v in ds.variables.values():
        v.encoding = {}
    return ds


def status_counts(ds: xr.Dataset) -> dict[str, int]:
    """Number of samples per status."""
    s = ds["status"].values
    return {name: int(np.sum(s == code)) for name, code in STATUS_FLAGS.items()}


def file_sha256(path: str | Path) -> str:
    """sha256 of a file's bytes (the lander spec a case was simulated with)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def case_provenance_attrs(case_id: str, config: Mapping, lander_file: str | Path) -> tuple[dict, dict]:
    """(config subset the samples depend on, extra provenance attributes) of a case."""
    from landsafe.campaigns.shards import position_radius
    from landsafe.lander import load_lander_spec

    case = parse_case(case_id)
    sampling = {k: v for k, v in config["sampling"].items() if k != "shard_size"}
    scope = {"run": {"seed": config["run"]["seed"]}, "sampling": sampling,
             "touchdown": config.get("touchdown", {}), "lander_spec_sha256": file_sha256(lander_file)}
    attrs = {
        "case_id": case_id,
        "lander": case.lander,
        "slope_deg": case.slope_deg,
        "terrain": f"{case.slope_deg} deg plane, {case.feature.describe()}",
        "feature": case.feature.code,
        "soil": case.soil,
        "gravity": case.gravity,
        "sampling_ranges": json.dumps(sampling["ranges"], sort_keys=True),
        "sampling_ranges_units": "m s-1 (velocities), deg (angles)",
        "n_samples": int(sampling["n_samples"]),
        "position_radius_m": position_radius(case, load_lander_spec(lander_file)),
        "lander_spec": str(lander_file),
        "lander_spec_sha256": scope["lander_spec_sha256"],
        "config_hash_scope": "run.seed, sampling (without shard_size), touchdown, lander spec",
    }
    return scope, attrs
