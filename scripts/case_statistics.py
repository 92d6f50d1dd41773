"""Snakemake shim: a campaign -> results/statistics/{case}.json + ECDF and QQ plots (thesis 6.3.1)."""

from landsafe.logs import setup_logging

log = setup_logging(snakemake.log[0])  # noqa: F821

import xarray as xr  # noqa: E402

from landsafe.io import write_json  # noqa: E402
from landsafe.lander import load_lander_spec  # noqa: E402
from landsafe.provenance import provenance  # noqa: E402
from landsafe.stats.case_statistics import case_statistics, case_weights, lander_limits  # noqa: E402
from landsafe.stats.plots import plot_case_ecdf, plot_case_qq  # noqa: E402

sm = snakemake  # noqa: F821
with xr.open_dataset(sm.input.campaign, engine="netcdf4") as ds:
    ds = ds.load()
record = case_statistics(ds, lander_limits(load_lander_spec(sm.input.lander)), sm.params.gnc, sm.params.statistics)
for mode, m in record["modes"].items():
    if m.get("status") == "ok":
        log.info("%s: P = %.4g, bound %.4g (N %d, ESS %.1f)", mode, m["estimate"], m["upper_bound"], m["n"], m["ess"])
write_json(sm.output.json, record, provenance(sm.config, case_id=sm.wildcards.case,
                                              campaign_config_hash=ds.attrs.get("config_hash", "")))
weights, _ = case_weights(ds, sm.params.gnc)
plot_case_ecdf(ds, weights, record, sm.output.ecdf)
plot_case_qq(ds, weights, record, sm.output.qq)
