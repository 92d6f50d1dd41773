"""The statistics stage (thesis 6.3, 8.2): rules ``case_statistics`` and ``failure_models``.

Stage contract (docs/architecture.md): one ``run_<rule>(job)`` per rule, the one call of its
``scripts/`` shim, with the typed sections ``gnc``, ``statistics`` and the analysis ``group``
from the job's params; the steps are :func:`landsafe.stats.case_statistics.case_statistics` and
:func:`landsafe.stats.failure_models.build_failure_model`.
"""

from __future__ import annotations

import json
from pathlib import Path

from landsafe.io import write_json
from landsafe.logs import setup_logging
from landsafe.provenance import provenance

__all__ = ["run_case_statistics", "run_failure_models"]


def run_case_statistics(job) -> None:
    """Rule ``case_statistics``: a campaign -> statistics/{case}.json, ECDF and QQ plots (6.3.1)."""
    log = setup_logging(job.log[0])

    from landsafe.campaigns.aggregate import read_campaign_file
    from landsafe.lander import load_lander_spec
    from landsafe.stats.case_statistics import case_statistics, case_weights, lander_limits
    from landsafe.stats.plots import plot_case_ecdf, plot_case_qq

    ds = read_campaign_file(job.input.campaign)
    gnc = job.params.gnc
    record = case_statistics(ds, lander_limits(load_lander_spec(job.input.lander)), gnc, job.params.statistics)
    for mode, m in record["modes"].items():
        if m.get("status") == "ok":
            log.info("%s: P = %.4g, bound %.4g (N %d, ESS %.1f)", mode, m["estimate"], m["upper_bound"], m["n"],
                     m["ess"])
    write_json(job.output.json, record, provenance(job.config, case_id=job.wildcards.case,
                                                   campaign_config_hash=ds.attrs.get("config_hash", "")))
    weights, _ = case_weights(ds, gnc)
    plot_case_ecdf(ds, weights, record, job.output.ecdf)
    plot_case_qq(ds, weights, record, job.output.qq)


def run_failure_models(job) -> None:
    """Rule ``failure_models``: the case statistics of a group -> failure_models/{group}.json + plot (6.3.2, 8.2)."""
    log = setup_logging(job.log[0])

    import xarray as xr

    from landsafe.stats.failure_models import build_failure_model, campaign_touchdowns
    from landsafe.stats.plots import plot_failure_model

    def touchdowns(campaign, record):
        with xr.open_dataset(campaign, engine="netcdf4") as ds:
            return campaign_touchdowns(ds.load(), record, job.params.gnc, job.params.statistics)

    records = [json.loads(Path(p).read_text()) for p in job.input.cases]
    group_touchdowns = [touchdowns(c, r) for c, r in zip(job.input.campaigns, records)]
    clearance, clearance_touchdowns = None, None
    if "clearance" in job.input.keys():
        clearance = json.loads(Path(job.input.clearance).read_text())
        clearance_touchdowns = touchdowns(job.input.clearance_campaign, clearance)
    model = build_failure_model(job.params.group, records, clearance, job.params.statistics, group_touchdowns,
                                clearance_touchdowns)
    for mode, m in model["modes"].items():
        log.info("%s: %s %s", mode, m["kind"], m.get("reason", ""))
    write_json(job.output.json, model, provenance(job.config, group=job.wildcards.group))
    plot_failure_model(model, records, job.output.plot)
