"""Snakemake shim: the shards of a case -> results/campaigns/{case}.nc"""

from landsafe.logs import setup_logging

log = setup_logging(snakemake.log[0])  # noqa: F821

from landsafe.campaigns.aggregate import aggregate_shards, case_provenance_attrs, status_counts  # noqa: E402
from landsafe.campaigns.config import SamplingConfig  # noqa: E402
from landsafe.campaigns.sampling import ranges_si  # noqa: E402
from landsafe.io import write_netcdf  # noqa: E402
from landsafe.provenance import provenance  # noqa: E402

sm = snakemake  # noqa: F821
sampling = SamplingConfig.model_validate(sm.params.sampling)
ds = aggregate_shards(list(sm.input.shards), sampling.n_samples, ranges_si(sampling.ranges))
config = {"run": {"seed": sm.params.seed}, "sampling": sm.params.sampling, "touchdown": sm.params.touchdown}
scope, attrs = case_provenance_attrs(sm.wildcards.case, config, sm.input.lander)
counts = status_counts(ds)
attrs.update({f"n_{k}": v for k, v in counts.items()}, case_study=sm.config["run"]["case_study"])
write_netcdf(ds, sm.output[0], provenance(scope, **attrs))
log.info("wrote %s: %s", sm.output[0], counts)
