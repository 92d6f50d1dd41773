"""Snakemake shim: per-case statistics of a group -> results/failure_models/{group}.json + plot (6.3.2, 8.2)."""

from landsafe.logs import setup_logging

log = setup_logging(snakemake.log[0])  # noqa: F821

import json  # noqa: E402

from landsafe.io import write_json  # noqa: E402
from landsafe.provenance import provenance  # noqa: E402
from landsafe.stats.failure_models import build_failure_model  # noqa: E402
from landsafe.stats.plots import plot_failure_model  # noqa: E402

sm = snakemake  # noqa: F821
records = [json.loads(open(p).read()) for p in sm.input.cases]
clearance = json.loads(open(sm.input.clearance).read()) if "clearance" in sm.input.keys() else None
model = build_failure_model(sm.params.group, records, clearance, sm.params.statistics)
for mode, m in model["modes"].items():
    log.info("%s: %s %s", mode, m["kind"], m.get("reason", ""))
write_json(sm.output.json, model, provenance(sm.config, group=sm.wildcards.group))
plot_failure_model(model, records, sm.output.plot)
