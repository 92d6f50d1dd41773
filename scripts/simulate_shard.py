"""Snakemake shim: one shard of a case's sampling series -> results/campaigns/shards/{case}/{shard}.nc"""

from landsafe.logs import setup_logging

log = setup_logging(snakemake.log[0])  # noqa: F821

from landsafe.campaigns.shards import STATUS_FLAGS, run_case_shard  # noqa: E402
from landsafe.io import write_netcdf  # noqa: E402
from landsafe.provenance import provenance  # noqa: E402

sm = snakemake  # noqa: F821
case, shard = sm.wildcards.case, int(sm.wildcards.shard)
ds = run_case_shard(case, shard, sm.params.seed, sm.params.sampling, sm.input.lander, sm.params.touchdown,
                    logger=log)
write_netcdf(ds, sm.output[0], provenance(sm.config, case_id=case, shard=shard))
log.info("wrote %s (%d samples, %d failed)", sm.output[0], ds.sizes["sample"], int((ds["status"] == STATUS_FLAGS["failed"]).sum()))
