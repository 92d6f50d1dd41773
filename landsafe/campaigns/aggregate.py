"""Concatenate the shards of a case into one Dataset (``results/campaigns/{case}.nc``).

Dimension ``sample`` (integer coordinate, CF standard_name ``realization``), one variable per
touchdown condition and per measure, the ``status`` flags; every variable carries ``units``
and ``long_name``. The sampled ranges are stored on the condition variables
(``sampled_lower`` / ``sampled_upper``, SI) because the weights of eq. 6.17 are truncated to
them. The global provenance attributes depend only on what the samples depend on (seed,
sampling ranges and count, lander spec, touchdown settings, the case), never on the shard
size, so the same case gives the same file whatever the sharding. The proposal the samples were
drawn from (``landsafe.campaigns.proposal``) is stored in the global attributes
(``sampling_proposal``, ``sampling_alpha``, ``sampling_design_gnc``): the weights p / q read q
from there.

A shard or campaign file that netCDF cannot read (a job killed while writing, a full disk) is
refused by :func:`read_campaign_file` with its path and the command that rebuilds it.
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

__all__ = ["UnreadableCampaignFile", "read_campaign_file", "aggregate_shards", "case_provenance_attrs",
           "status_counts", "file_sha256"]


class UnreadableCampaignFile(ValueError):
    """A shard or campaign netCDF file that cannot be read; the message names it and its rebuild."""


def read_campaign_file(path: str | Path) -> xr.Dataset:
    """Load a shard (``results/campaigns/shards/{case}/{shard}.nc``) or campaign file into memory.

    Raises
    ------
    UnreadableCampaignFile
        The file is missing, truncated or corrupt (netCDF/HDF5 error): the message names the file
        and says to delete it and rerun the job that writes it with snakemake.
    """
    path = Path(path)
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            return ds.load()
    except (OSError, RuntimeError, ValueError, KeyError) as err:  # netCDF4 raises OSError "HDF error", ...
        raise UnreadableCampaignFile(
            f"campaign file {path} cannot be read ({type(err).__name__}: {err}); it is truncated or corrupt "
            f"(a job stopped while writing it?). Rebuild it: delete it and rerun the job that writes it, "
            f"`rm {path} && snakemake --configfile <your config> --cores 2 {path}`, then rerun the workflow.") from err


def aggregate_shards(shards: Sequence[xr.Dataset | str | Path], n_samples: int,
                     ranges_si: Mapping[str, tuple[float, float]], proposal=None) -> xr.Dataset:
    """One Dataset of samples 0..n-1 from shard Datasets (or netCDF paths); checks completeness.

    ``proposal`` (:class:`landsafe.campaigns.proposal.Proposal`, None = the shell on ``ranges_si``)
    is stored in the global attributes.
    """
    from landsafe.campaigns.proposal import Proposal

    parts = [read_campaign_file(s) if isinstance(s, (str, Path)) else s for s in shards]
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
    proposal = proposal or Proposal("shell", dict(ranges_si))
    if dict(proposal.ranges) != {k: tuple(ranges_si[k]) for k in CONDITIONS}:
        raise ValueError("aggregate_shards: the proposal's box differs from the sampled ranges")
    ds.attrs.update(proposal.attrs())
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
        "Conventions": "CF-1.10",
    }
    return scope, attrs
