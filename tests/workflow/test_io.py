"""Result-file conventions of landsafe.io: CF attributes, provenance, atomic writes."""

import json
import signal
import subprocess
import sys
import textwrap

import affine
import numpy as np
import pytest
import xarray as xr

from landsafe.io import atomic_output, read_table, write_json, write_netcdf, write_table
from landsafe.provenance import config_hash, provenance
from landsafe.raster import write_array

LUNAR_WKT = ('PROJCS["Moon south polar stereographic",GEOGCS["Moon",DATUM["D_Moon",SPHEROID["Moon",1737400,0]],'
             'PRIMEM["Reference_Meridian",0],UNIT["degree",0.0174532925199433]],PROJECTION["Polar_Stereographic"],'
             'PARAMETER["latitude_of_origin",-90],PARAMETER["central_meridian",0],PARAMETER["false_easting",0],'
             'PARAMETER["false_northing",0],UNIT["metre",1]]')


def _dataset():
    sample = xr.DataArray(np.arange(4), dims="sample",
                          attrs={"long_name": "sample index", "units": "1", "standard_name": "realization"})
    return xr.Dataset({"v_vertical": ("sample", np.linspace(1, 3, 4), {"long_name": "vertical velocity", "units": "m s-1"})},
                      coords={"sample": sample})


def test_netcdf_carries_provenance_and_cf_attributes(tmp_path):
    prov = provenance({"run": {"seed": 3}}, case_id="RLL-S00-F-R-L")
    write_netcdf(_dataset(), tmp_path / "a.nc", prov, title="a test file")
    with xr.open_dataset(tmp_path / "a.nc") as ds:
        assert ds.attrs["case_id"] == "RLL-S00-F-R-L" and ds.attrs["seed"] == 3
        assert ds.attrs["config_hash"] == config_hash({"run": {"seed": 3}})
        assert ds["v_vertical"].attrs["units"] == "m s-1"
        assert ds["sample"].attrs["standard_name"] == "realization"


def test_netcdf_without_units_is_refused_and_nothing_written(tmp_path):
    ds = _dataset()
    ds["v_vertical"].attrs.pop("units")
    with pytest.raises(ValueError, match="v_vertical"):
        write_netcdf(ds, tmp_path / "a.nc", {}, title="t")
    assert list(tmp_path.iterdir()) == []


def test_raster_passes_planetary_crs_and_transform_through(tmp_path):
    import rasterio

    transform = affine.Affine(2.0, 0.0, -15472.0, 0.0, -2.0, 150986.0)
    write_array(tmp_path / "r.tif", np.arange(12.0).reshape(3, 4), crs_wkt=LUNAR_WKT, transform=transform,
                provenance={"case_study": "x"}, units="deg", description="slope")
    with rasterio.open(tmp_path / "r.tif") as src:
        assert src.transform == transform
        assert src.crs.to_dict().get("R", src.crs.to_dict().get("a")) in (1737400, 1737400.0) or "1737400" in src.crs.to_wkt()
        assert src.profile["compress"] == "lzw" and src.profile["tiled"]
        assert np.isnan(src.nodata)
        assert src.tags(1)["units"] == "deg" and src.tags()["case_study"] == "x"


def test_table_has_json_twin_with_units(tmp_path):
    write_table(tmp_path / "t.csv", [{"slope": 5.0, "p": 1e-3}], units={"slope": "deg", "p": "1"},
                provenance={"config_hash": "abc"})
    assert read_table(tmp_path / "t.csv") == [{"slope": "5.0", "p": "0.001"}]
    twin = json.loads((tmp_path / "t.json").read_text())
    assert twin["columns"]["slope"]["unit"] == "deg" and twin["provenance"]["config_hash"] == "abc"
    with pytest.raises(ValueError, match="p"):
        write_table(tmp_path / "u.csv", [{"p": 1}], units={}, provenance={})


def test_json_nan_becomes_null(tmp_path):
    write_json(tmp_path / "a.json", {"x": float("nan"), "y": np.float64(2.0)}, {"seed": 1})
    assert json.loads((tmp_path / "a.json").read_text()) == {"x": None, "y": 2.0, "provenance": {"seed": 1}}


def test_failed_block_leaves_no_output(tmp_path):
    with pytest.raises(RuntimeError):
        with atomic_output(tmp_path / "out.nc") as tmp:
            tmp.write_bytes(b"partial")
            raise RuntimeError("simulated crash")
    assert list(tmp_path.iterdir()) == []


def test_killed_writer_leaves_nothing_that_looks_complete(tmp_path):
    """SIGKILL mid-write (no cleanup runs): the target name never appears."""
    target = tmp_path / "campaign.nc"
    script = textwrap.dedent(f"""
        import sys, time
        from landsafe.io import atomic_output
        with atomic_output({str(target)!r}) as tmp:
            with open(tmp, "wb") as fh:
                fh.write(b"x" * 1000); fh.flush()
                print("writing", flush=True)
                time.sleep(60)
    """)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "writing"
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)
    assert not target.exists()
    assert all(p.name.startswith(".") for p in tmp_path.iterdir())


def test_provenance_is_deterministic_and_complete():
    a = provenance({"run": {"seed": 1, "case_study": "s"}, "x": [1, 2]}, case_id="C", ranges={"v": [1, 3]})
    b = provenance({"x": [1, 2], "run": {"case_study": "s", "seed": 1}}, case_id="C", ranges={"v": [1, 3]})
    assert a == b
    for key in ("config_hash", "landsafe_version", "drake_version", "python_version", "seed", "case_study"):
        assert key in a
    assert provenance({"run": {"seed": 2}})["config_hash"] != provenance({"run": {"seed": 1}})["config_hash"]
