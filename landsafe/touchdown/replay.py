"""Replay one touchdown: a campaign sample or an LEM-4C drop test as an animation and a time-series plot.

    python -m landsafe.touchdown.replay results/campaigns/RLL-S25-C40-R-L.nc --sample 137 --html out.html

reruns sample 137 of that case from what its netCDF records: the sampled conditions (exact
floats), the case (terrain, soil, gravity from the case id) and the lander spec file named in
its provenance (its sha256 is checked). The touchdown settings are the ``touchdown:`` section of
``--configfile`` (default: the package defaults, as in config/ci.yaml and config/config.yaml).
The rerun is deterministic, so its status and measures must equal the stored ones; if they do
not (another config, another lander file, another landsafe version), the command says so and
exits 1 instead of showing a different touchdown. It writes the Meshcat animation
(``landsafe.touchdown.animation``) and, next to it (``--plot``, default ``<html>.png``), the
time series in the manner of Figs. 5-4/5-5.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from landsafe.touchdown.animation import record_trajectory, write_animation


def _same(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or a == b


def replay_sample(netcdf: str | Path, sample: int, html: str | Path, plot: str | Path | None = None,
                  touchdown: dict | None = None, lander_file: str | Path | None = None) -> dict:
    """Rerun ``sample`` of a campaign netCDF with ``record=True``; write its animation and plot.

    Returns {"status", "measures", "html", "plot"}. Raises ValueError when the sample is absent,
    the lander file is missing or changed, or the rerun does not reproduce the stored values."""
    import xarray as xr

    from landsafe.campaigns.aggregate import file_sha256
    from landsafe.campaigns.cases import parse_case
    from landsafe.campaigns.shards import CONDITION_ATTRS, STATUS_FLAGS, case_terrain
    from landsafe.lander import load_lander_spec
    from landsafe.touchdown import MEASURES, TouchdownConditions, simulate_touchdown
    from landsafe.schema import typed
    from landsafe.touchdown.config import TouchdownConfig
    from landsafe.touchdown.validation.plots import plot_drop_test

    netcdf = Path(netcdf)
    with xr.open_dataset(netcdf) as ds:
        if sample not in ds["sample"].values:
            raise ValueError(f"{netcdf}: no sample {sample} (samples {int(ds['sample'].min())}.."
                             f"{int(ds['sample'].max())})")
        row = ds.sel(sample=sample).load()
        attrs = dict(ds.attrs)
    case_id = attrs["case_id"]
    lander_file = Path(lander_file or attrs["lander_spec"])
    if not lander_file.is_file():
        raise ValueError(f"{netcdf}: lander spec {lander_file} (attribute lander_spec) not found; "
                         "run from the repository root or pass --lander")
    if file_sha256(lander_file) != attrs["lander_spec_sha256"]:
        raise ValueError(f"{lander_file} changed since {netcdf} was written (lander_spec_sha256 differs)")
    spec = load_lander_spec(lander_file)
    case = parse_case(case_id)
    terrain = case_terrain(case)
    conditions = TouchdownConditions(**{k: float(row[k]) for k in CONDITION_ATTRS})
    settings = typed(touchdown, TouchdownConfig)
    result = simulate_touchdown(spec, terrain, conditions, soil=case.soil, gravity=case.gravity, settings=settings,
                                record=True)
    stored_status = {v: k for k, v in STATUS_FLAGS.items()}[int(row["status"])]
    differ = [k for k in MEASURES if not _same(result.measures[k], float(row[k]))]
    if result.status != stored_status or differ:
        raise ValueError(f"{netcdf} sample {sample}: the rerun gives status {result.status} (stored "
                         f"{stored_status}) and differs in {differ or 'no measure'}; the netCDF was made with "
                         "other touchdown settings (pass its config with --configfile) or another version")
    trajectory = record_trajectory(spec, terrain, conditions, soil=case.soil, gravity=case.gravity, settings=settings)
    if not np.array_equal(trajectory.final_state, result.final_state):
        raise RuntimeError("animation rerun and simulate_touchdown disagree (landsafe.touchdown.animation)")
    title = f"{case_id} sample {sample}: {result.status}"
    html = write_animation(html, spec, terrain, trajectory, title=title)
    plot = Path(plot) if plot else html.with_suffix(".png")
    if result.timeseries is not None:
        plot_drop_test(result.timeseries.assign_attrs(status=result.status), 0, plot, title=title)
    else:
        plot = None
    return {"status": result.status, "measures": result.measures, "html": html, "plot": plot}


def animate_drop_test(spec, number: int, cfg, settings, html: str | Path) -> Path:
    """Write the animation of LEM-4C drop test ``number`` (the run of ``validation.run_drop_test``)."""
    from landsafe.touchdown.validation.drop_tests import DROP_TESTS, drop_test_setup

    terrain, conditions, mu = drop_test_setup(spec, DROP_TESTS[number], cfg)
    settings = settings.model_copy(update={"t_max": cfg.t_max})
    trajectory = record_trajectory(spec, terrain, conditions, soil="R", gravity=cfg.gravity, settings=settings, mu=mu)
    return write_animation(html, spec, terrain, trajectory, title=f"LEM-4C drop test {number}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m landsafe.touchdown.replay", description=__doc__.split("\n\n")[0])
    parser.add_argument("netcdf", help="campaign file results/campaigns/<case>.nc")
    parser.add_argument("--sample", type=int, required=True, help="sample index i of the case")
    parser.add_argument("--html", required=True, help="animation to write (self-contained HTML)")
    parser.add_argument("--plot", help="time-series plot to write (default: the HTML path with .png)")
    parser.add_argument("--configfile", help="config whose touchdown: section made the netCDF (default: defaults)")
    parser.add_argument("--lander", help="lander spec file (default: the netCDF's lander_spec attribute)")
    args = parser.parse_args(argv)
    touchdown = None
    if args.configfile:
        import yaml

        touchdown = (yaml.safe_load(Path(args.configfile).read_text()) or {}).get("touchdown") or {}
    try:
        out = replay_sample(args.netcdf, args.sample, args.html, args.plot, touchdown, args.lander)
    except (ValueError, OSError) as exc:
        print(f"replay: {exc}", file=sys.stderr)
        return 1
    print(f"{args.netcdf} sample {args.sample}: {out['status']}; wrote {out['html']}"
          + (f" and {out['plot']}" if out["plot"] else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
