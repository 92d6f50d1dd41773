"""Snakemake shim of rule safety: failure maps + P0/P1 -> Table 8-8 (thesis eq. 1.3, 8.4)."""

import json
from pathlib import Path

from landsafe.assessment.failure_maps import MODES
from landsafe.assessment.plots import plot_contributions
from landsafe.assessment.run import SAFETY_COLUMNS, build_safety, safety_markdown
from landsafe.io import atomic_output, write_table
from landsafe.logs import setup_logging
from landsafe.provenance import provenance

log = setup_logging(snakemake.log[0])  # noqa: F821 (injected by Snakemake)
sm = snakemake  # noqa: F821
site = sm.wildcards.site
log.info("safety of %s: failure maps + P0/P1 -> Table 8-8", site)
summary = json.loads(Path(sm.input.summary).read_text())
prov = provenance(sm.config, stage="assessment", site=site, lander=sm.params.lander,
                  aggregation="mean of pixel P_fail with centres in the cell; nodata and outside-zone mass unassessed")
maps = {mode: sm.input[mode] for mode in MODES}
maps["any"] = sm.input.composite
rows, agg = build_safety(maps, {"p0": sm.input.p0, "p1": sm.input.p1})
units = {c: "1" for c in SAFETY_COLUMNS}
write_table(sm.output.csv, rows, units=units, provenance=prov, descriptions=SAFETY_COLUMNS)
with atomic_output(sm.output.md) as tmp:
    tmp.write_text(safety_markdown(rows, site, sm.params.lander, summary.get("unfitted"), summary.get("bound_only"),
                                   summary.get("fits"))
                   + f"\nProvenance: config_hash {prov['config_hash']}, landsafe {prov['landsafe_version']}.\n")
disp = agg["dispersion"]
plot_contributions(agg["cells"]["any"].p_fail, agg["cells"]["any"].assessed,
                   {k: r.values for k, r in disp.items()}, disp["p0"].rio.transform(), sm.output.png,
                   title=f"{sm.params.lander} at {site}: terms of eq. 1.3", dpi=int(sm.params.plot_dpi))
log.info("safety of %s written", site)
