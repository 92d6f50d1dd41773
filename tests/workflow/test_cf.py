"""The netCDF files meet CF-1.10 (issue 23): the global attributes of CF 2.6.2, UDUNITS units,
standard names from the CF table only, flag variables, coordinates without missing values,
strings as character arrays, and no timestamp anywhere (the same inputs give the same bytes).

The three kinds of file are built as the stages build them: a campaign shard and its aggregated
case (thesis 6.2) and a touchdown time series (the drop tests' layout, dims time / leg / strut).
Where a CF checker is installed (``cfchecks``, with the CF tables named by the environment, as it
cannot download them offline) it checks the files too.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import netCDF4
import numpy as np
import pytest
import xarray as xr

from landsafe.campaigns.aggregate import aggregate_shards
from landsafe.campaigns.sampling import ranges_si
from landsafe.campaigns.config import SamplingConfig
from landsafe.campaigns.shards import SampleResult, run_case_shard
from landsafe.io import CF_GLOBAL_ATTRIBUTES, CF_STANDARD_NAMES, write_netcdf
from landsafe.provenance import provenance
from workflow_helpers import REPO

RLL = REPO / "config" / "landers" / "rll.yaml"
CONFIG = {"run": {"seed": 11, "case_study": "cf"}}
#: Unit symbols of UDUNITS-2 that the files use or may use (SI, with rad and the dimensionless 1).
SYMBOLS = {"1", "m", "s", "kg", "N", "rad", "Pa", "J", "W", "K", "sr", "Hz"}
TIMESTAMP = re.compile(r"\d{4}-\d{2}-\d{2}|\d{1,2}:\d{2}(:\d{2})?|\b(19|20)\d{2}\d{4}\b")


def _shard_and_case(tmp_path: Path) -> list[Path]:
    def fake(cond):
        if cond["v_vertical"] > 2.5:
            return SampleResult("failed", "diverged at t = 0.1 s", {"primary_stroke": float("nan")})
        return SampleResult("stable", "", {"primary_stroke": 0.01 * cond["v_vertical"]})

    sampling = {"n_samples": 6, "shard_size": 6, "proposal": "shell"}   # the seed-11 draws hold one v_v > 2.5
    ds = run_case_shard("RLL-S10-F-R-L", 0, 11, sampling, RLL, simulate=fake,
                        measures={"primary_stroke": ("m", "maximum primary-strut stroke (eq. 6.14)")})
    shard = tmp_path / "shard.nc"
    write_netcdf(ds, shard, provenance(CONFIG, case_id="RLL-S10-F-R-L", shard=0), title="a campaign shard")
    cfg = SamplingConfig(**sampling)
    case = tmp_path / "case.nc"
    write_netcdf(aggregate_shards([shard], 6, ranges_si(cfg.ranges)), case, provenance(CONFIG, case_id="RLL-S10-F-R-L"),
                 title="a campaign case", source="landsafe touchdown simulation (stand-in)")
    return [shard, case]


def _timeseries(tmp_path: Path) -> Path:
    from landsafe.lander import load_lander_spec
    from landsafe.touchdown import TouchdownConditions, simulate_touchdown
    from landsafe.touchdown.config import TouchdownConfig
    from landsafe.touchdown.terrain import plane_terrain

    res = simulate_touchdown(load_lander_spec(RLL), plane_terrain(0.0), TouchdownConditions(v_vertical=2.0),
                             soil="R", settings=TouchdownConfig(t_max=0.05, record_every=5), record=True)
    path = tmp_path / "series.nc"
    write_netcdf(res.timeseries.assign_attrs(status=res.status), path, provenance(CONFIG, lander="RLL"),
                 title="a touchdown time series")
    return path


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> list[Path]:
    tmp = tmp_path_factory.mktemp("cf")
    return [*_shard_and_case(tmp), _timeseries(tmp)]


def _is_udunits(units: str) -> bool:
    """A product of UDUNITS-2 symbols with integer exponents ("m s-2", "kg m2", "1")."""
    return all(re.fullmatch(r"([A-Za-z]+)(-?\d+)?", t) and re.fullmatch(r"([A-Za-z]+|1)(-?\d+)?", t).group(1)
               in SYMBOLS for t in units.split()) if units != "1" else True


def test_global_attributes_of_cf_2_6_2(files):
    for path in files:
        with netCDF4.Dataset(path) as nc:
            attrs = {k: nc.getncattr(k) for k in nc.ncattrs()}
        assert list(attrs)[:len(CF_GLOBAL_ATTRIBUTES)] == list(CF_GLOBAL_ATTRIBUTES), path.name
        assert attrs["Conventions"] == "CF-1.10"
        for key in CF_GLOBAL_ATTRIBUTES:
            assert isinstance(attrs[key], str) and attrs[key].strip(), (path.name, key)
        assert "config with sha256 " + attrs["config_hash"] in attrs["history"]      # provenance, stated
        assert "seed 11" in attrs["history"] and "Witte" in attrs["references"]
        assert not TIMESTAMP.search(attrs["history"]), attrs["history"]


def test_variables_carry_cf_attributes(files):
    for path in files:
        with netCDF4.Dataset(path) as nc:
            for name, var in nc.variables.items():
                attrs = {k: var.getncattr(k) for k in var.ncattrs()}
                assert attrs.get("long_name"), (path.name, name)
                if "standard_name" in attrs:
                    assert attrs["standard_name"] in CF_STANDARD_NAMES, (path.name, name)
                if var.dtype == "S1":                                    # a string, as characters
                    assert "units" not in attrs, (path.name, name)
                elif "flag_values" in attrs:
                    flags = np.asarray(attrs["flag_values"])
                    assert flags.dtype == var.dtype and flags.size == len(attrs["flag_meanings"].split())
                else:
                    assert _is_udunits(attrs["units"]), (path.name, name, attrs["units"])
                if name in nc.dimensions:                                 # a coordinate variable
                    assert "_FillValue" not in attrs, (path.name, name)
                    assert np.all(np.diff(var[:]) > 0), (path.name, name)
                assert var.dtype != str, f"{path.name}: {name} is a variable-length string"


def test_strings_read_back_as_written(files):
    shard, case, _ = files
    with xr.open_dataset(case) as ds:
        reasons = ds["reason"].astype(str).values.tolist()
        status = ds["status"].values
    assert [r for r in reasons if r] == ["diverged at t = 0.1 s"] * int((status == 2).sum()) and (status == 2).any()


def test_the_same_inputs_give_the_same_bytes(tmp_path, files):
    again = _shard_and_case(tmp_path)
    assert [p.read_bytes() for p in again] == [p.read_bytes() for p in files[:2]]


@pytest.mark.parametrize("edit, message", [
    (lambda ds: ds["v_vertical"].attrs.update(standard_name="vertical_speed"), "standard_name 'vertical_speed'"),
    (lambda ds: ds["reason"].attrs.update(units="1"), "string variable takes no 'units'"),
    (lambda ds: ds["status"].attrs.update(flag_meanings="stable unstable"), "one value per flag_meanings word"),
    (lambda ds: ds["status"].attrs.pop("flag_values"), "needs both flag_values and flag_meanings"),
], ids=["standard_name outside the table", "units on a string", "flags and meanings", "flag_values missing"])
def test_the_writer_refuses_what_cf_forbids(tmp_path, files, edit, message):
    with xr.open_dataset(files[0]) as ds:
        ds = ds.load()
    edit(ds)
    with pytest.raises(ValueError, match=message):
        write_netcdf(ds, tmp_path / "x.nc", {}, title="t")
    with pytest.raises(ValueError, match="no title"):
        write_netcdf(xr.Dataset(), tmp_path / "y.nc", {})
    assert not (tmp_path / "x.nc").exists()


def test_udunits_accepts_every_unit(files):
    """UDUNITS-2 itself, where its command-line tool is installed (apt: udunits-bin)."""
    tool = shutil.which("udunits2")
    if tool is None:
        pytest.skip("udunits2 (apt package udunits-bin) is not installed")
    units = set()
    for path in files:
        with netCDF4.Dataset(path) as nc:
            units |= {v.getncattr("units") for v in nc.variables.values() if "units" in v.ncattrs()}
    for u in sorted(units):
        out = subprocess.run([tool, "-H", u, "-W", ""], capture_output=True, text=True, timeout=30)
        assert out.returncode == 0 and "Don't recognize" not in out.stderr + out.stdout, (u, out.stderr)


@pytest.mark.cfchecker
def test_the_cf_checker_finds_nothing(tmp_path, files):
    """``cfchecks`` (pip install cfchecker; needs libudunits2) with the CF tables given by
    CF_STANDARD_NAME_TABLE, CF_AREA_TYPES, CF_REGION_NAMES (paths; it cannot download them
    offline). cfchecker 4.1 knows CF up to 1.8: the files are checked against the 1.8 rules."""
    tool = os.environ.get("CFCHECKS") or shutil.which("cfchecks")
    tables = [os.environ.get(k) for k in ("CF_STANDARD_NAME_TABLE", "CF_AREA_TYPES", "CF_REGION_NAMES")]
    if tool is None or not all(tables):
        pytest.skip("cfchecks or the CF tables (CF_STANDARD_NAME_TABLE, CF_AREA_TYPES, CF_REGION_NAMES) absent")
    with open(tables[0]) as fh:
        table = fh.read()
    for name in CF_STANDARD_NAMES:
        assert f'<entry id="{name}"' in table
    for original in files:
        # it refuses a Conventions newer than it knows: a copy that names CF-1.8 gets its checks
        path = tmp_path / original.name
        shutil.copy(original, path)
        with netCDF4.Dataset(path, "a") as nc:
            nc.setncattr("Conventions", "CF-1.8")
        out = subprocess.run([tool, "-v", "1.8", "-s", tables[0], "-a", tables[1], "-r", tables[2], str(path)],
                             capture_output=True, text=True, timeout=300)
        text = out.stdout + out.stderr
        assert "ERRORS detected: 0" in text and "WARNINGS given: 0" in text, text[-3000:]
