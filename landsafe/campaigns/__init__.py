"""landsafe.campaigns: the sampling shell of thesis 6.2 -- cases, sampling, sharded runs, campaign files.

Modules: ``config`` (SamplingConfig, AnalysisGroup), ``cases`` (case ids), ``sampling``
(deterministic uniform samples, eq. 6.11), ``shards`` (run a shard, injectable simulator),
``aggregate`` (one netCDF per case), ``targets`` (file lists of the Snakemake rules),
``benchmark`` (seconds per touchdown). See docs/campaigns.md.
"""
