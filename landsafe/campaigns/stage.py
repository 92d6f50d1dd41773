"""The campaigns stage (thesis 6.2): rules ``simulate_shard`` and ``aggregate_case``.

Stage contract (docs/architecture.md): one ``run_<rule>(job)`` per rule, the one call of its
``scripts/`` shim, with the typed sections ``sampling`` and ``touchdown`` from the job's params;
the steps are :func:`landsafe.campaigns.shards.run_case_shard` and
:func:`landsafe.campaigns.aggregate.aggregate_shards`.
"""

from __future__ import annotations

from landsafe.campaigns.aggregate import aggregate_shards, case_provenance_attrs, status_counts
from landsafe.campaigns.config import SamplingConfig
from landsafe.campaigns.proposal import Proposal
from landsafe.campaigns.sampling import ranges_si
from landsafe.campaigns.shards import STATUS_FLAGS, run_case_shard
from landsafe.io import write_netcdf
from landsafe.logs import setup_logging
from landsafe.provenance import provenance
from landsafe.schema import typed

__all__ = ["run_simulate_shard", "run_aggregate_case"]


def run_simulate_shard(job) -> None:
    """Rule ``simulate_shard``: one shard of a case's sampling series -> shards/{case}/{shard}.nc."""
    log = setup_logging(job.log[0])
    case, shard = job.wildcards.case, int(job.wildcards.shard)
    ds = run_case_shard(case, shard, job.params.seed, job.params.sampling, job.input.lander, job.params.touchdown,
                        logger=log)
    write_netcdf(ds, job.output[0], provenance(job.config, case_id=case, shard=shard))
    log.info("wrote %s (%d samples, %d failed)", job.output[0], ds.sizes["sample"],
             int((ds["status"] == STATUS_FLAGS["failed"]).sum()))


def run_aggregate_case(job) -> None:
    """Rule ``aggregate_case``: the shards of a case -> campaigns/{case}.nc, with the case's provenance."""
    log = setup_logging(job.log[0])
    sampling = typed(job.params.sampling, SamplingConfig)
    box = ranges_si(sampling.ranges)
    ds = aggregate_shards(list(job.input.shards), sampling.n_samples, box, Proposal.from_sampling(sampling, box))
    config = {"run": {"seed": job.params.seed}, "sampling": job.params.sampling, "touchdown": job.params.touchdown}
    scope, attrs = case_provenance_attrs(job.wildcards.case, config, job.input.lander)
    counts = status_counts(ds)
    attrs.update({f"n_{k}": v for k, v in counts.items()}, case_study=job.config["run"]["case_study"])
    write_netcdf(ds, job.output[0], provenance(scope, **attrs))
    log.info("wrote %s: %s", job.output[0], counts)
