"""Shards never crash, keep failed samples, and aggregate to the same data whatever the shard size."""

import math

import numpy as np
import pytest
import xarray as xr

from landsafe.campaigns.aggregate import aggregate_shards, status_counts
from landsafe.campaigns.sampling import n_shards, ranges_si, sample_conditions, shard_indices
from landsafe.campaigns.config import SamplingConfig
from landsafe.campaigns.shards import SampleResult, run_shard
from landsafe.io import write_netcdf

RANGES = ranges_si(SamplingConfig(proposal="shell").ranges)  # the thesis's shell, Table 6-1
MEASURES = {"stability_distance": ("m", "minimum stability distance (eq. 6.12)"),
            "primary_stroke": ("m", "maximum primary strut stroke (eq. 6.14)")}


def analytic(cond):
    """A cheap stand-in for the simulator; raises or reports failure in parts of the space."""
    if cond["v_vertical"] > 2.9:
        raise FloatingPointError("integrator diverged")
    if cond["v_horizontal"] > 1.45:
        return SampleResult("failed", "step size underflow", {})
    d = 0.5 - 0.3 * cond["v_horizontal"] - 2.0 * abs(cond["pitch"])
    return SampleResult("stable" if d > 0 else "unstable", "",
                        {"stability_distance": d, "primary_stroke": 0.02 * cond["v_vertical"] ** 2})


def run_case(case, n, shard_size, tmp_path):
    paths = []
    for s in range(n_shards(n, shard_size)):
        idx = list(shard_indices(n, shard_size, s))
        ds = run_shard(sample_conditions(3, case, idx, RANGES), idx, analytic, MEASURES)
        p = tmp_path / f"{shard_size}" / f"{s:04d}.nc"
        write_netcdf(ds, p, {"case_id": case})
        paths.append(p)
    return aggregate_shards(paths, n, RANGES)


def test_failed_samples_are_kept_and_flagged(tmp_path):
    ds = run_case("RLL-S10-F-R-L", 60, 25, tmp_path)
    assert ds.sizes["sample"] == 60
    counts = status_counts(ds)
    assert sum(counts.values()) == 60 and counts["failed"] >= 1
    failed = ds["status"].values == 2
    assert np.all(np.isnan(ds["stability_distance"].values[failed]))
    reasons = ds["reason"].values[failed]
    assert all(r for r in reasons)
    assert any("FloatingPointError" in r for r in reasons) or any("underflow" in r for r in reasons)
    assert ds["sample"].attrs["standard_name"] == "realization"
    assert ds["v_vertical"].attrs["sampled_lower"] == 1.0


def test_shard_size_does_not_change_the_data(tmp_path):
    a = run_case("RLL-S10-F-R-L", 23, 7, tmp_path)
    b = run_case("RLL-S10-F-R-L", 23, 50, tmp_path)
    xr.testing.assert_identical(a, b)


def test_incomplete_shards_are_an_error(tmp_path):
    idx = [0, 1, 2]
    ds = run_shard(sample_conditions(3, "RLL-S10-F-R-L", idx, RANGES), idx, analytic, MEASURES)
    with pytest.raises(ValueError, match=r"expected 0..4 \(missing e.g. \[3, 4\], 0 duplicates\)"):
        aggregate_shards([ds], 5, RANGES)
    # the right count is not enough: a shard run twice in place of another is refused too
    with pytest.raises(ValueError, match=r"shards hold 6 samples, expected 0..5 \(missing e.g. \[3, 4, 5\], 3 dup"):
        aggregate_shards([ds, ds], 6, RANGES)
    with pytest.raises(ValueError, match="no shards"):
        aggregate_shards([], 5, RANGES)


def test_aggregated_reasons_are_strings_read_back_from_netcdf(tmp_path):
    """A shard read from its file holds ``reason`` as netCDF strings; the case file needs one
    object-of-str variable whatever the source (xarray would otherwise keep fixed-width bytes)."""
    idx = [0, 1]
    ds = run_shard(sample_conditions(3, "RLL-S10-F-R-L", idx, RANGES), idx, analytic, MEASURES)
    write_netcdf(ds, tmp_path / "s.nc", {"case_id": "RLL-S10-F-R-L"})
    agg = aggregate_shards([tmp_path / "s.nc"], 2, RANGES)
    assert agg["reason"].dtype == object and all(isinstance(r, str) for r in agg["reason"].values)


def test_unknown_status_becomes_failed():
    bad = lambda cond: SampleResult("exploded", "", {})  # noqa: E731
    ds = run_shard(sample_conditions(3, "RLL-S10-F-R-L", [0], RANGES), [0], bad, MEASURES)
    assert int(ds["status"][0]) == 2 and "unknown status" in str(ds["reason"].values[0])
    assert math.isnan(float(ds["primary_stroke"][0]))


def test_real_simulator_shard_size_does_not_change_the_data(tmp_path):
    from pathlib import Path

    from landsafe.campaigns.shards import run_case_shard

    spec = Path(__file__).resolve().parents[2] / "config" / "landers" / "rll.yaml"
    sampling = {"n_samples": 8, "shard_size": 7}
    runs = {}
    for size in (7, 50):
        cfg = {**sampling, "shard_size": size}
        parts = [run_case_shard("RLL-S10-F-R-L", s, 5, cfg, spec) for s in range(n_shards(8, size))]
        runs[size] = aggregate_shards(parts, 8, RANGES)
    xr.testing.assert_identical(runs[7], runs[50])
    assert set(np.unique(runs[7]["status"].values)) <= {0, 1, 2}


def test_a_truncated_shard_is_refused_by_name_with_its_rebuild(tmp_path):
    """Item 7 of issue 22: a shard cut short (a killed job) stops aggregation with the file's path
    and the snakemake command that rebuilds it, not a raw netCDF 'HDF error'."""
    from landsafe.campaigns.aggregate import UnreadableCampaignFile, read_campaign_file

    case = "RLL-S10-F-R-L"
    idx = list(range(6))
    shard = tmp_path / "results" / "campaigns" / "shards" / case / "0000.nc"
    write_netcdf(run_shard(sample_conditions(3, case, idx, RANGES), idx, analytic, MEASURES), shard, {"case_id": case})
    assert read_campaign_file(shard).sizes["sample"] == 6
    data = shard.read_bytes()
    shard.write_bytes(data[: len(data) // 2])
    with pytest.raises(UnreadableCampaignFile) as err:
        aggregate_shards([shard], 6, RANGES)
    message = str(err.value)
    assert str(shard) in message and "truncated or corrupt" in message
    assert f"rm {shard} && snakemake --configfile <your config> --cores 2 {shard}" in message
    with pytest.raises(UnreadableCampaignFile, match="missing.nc"):
        read_campaign_file(tmp_path / "missing.nc")
