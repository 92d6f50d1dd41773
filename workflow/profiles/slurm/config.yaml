# Snakemake 9 profile for SLURM clusters (snakemake-executor-plugin-slurm 2.8, installed with
# landsafe). From the repository root on a login node:
#
#   snakemake --profile workflow/profiles/slurm
#
# The plugin picks your default SLURM account and the cluster's default partition; to choose
# them add `slurm_account: <account>` / `slurm_partition: <partition>` under default-resources
# below (a --default-resources on the command line REPLACES this whole block). docs/cluster.md
# explains the choices: one SLURM job per campaign shard, short post-processing jobs grouped,
# assessment and dispersion as single larger jobs.

executor: slurm
jobs: 200                      # SLURM jobs in flight at once
latency-wait: 60               # s: shared-filesystem lag before an output counts as missing
retries: 1                     # one resubmission (node failures); a diverging run is a flagged sample, not a failure
keep-going: true
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
local-cores: 1                 # `rule all` runs on the login node and does nothing

slurm-logdir: logs/slurm
slurm-init-seconds-before-status-checks: 40
# squeue, not sacct: without SLURM accounting sacct fails, and plugin 2.8 then logs that only at
# debug level and treats finished jobs as running forever (measured on a one-node cluster,
# docs/cluster.md). squeue works with and without accounting.
slurm-status-command: squeue

default-resources:
  mem_mb: 2000
  runtime: 30                  # min
  cpus_per_task: 1

# Per-rule resources (mem_mb in MB, runtime in min). They replace the workflow's local defaults
# with cluster sizes that have headroom; the values measured here are in benchmarks/<rule>/.
set-resources:
  simulate_shard:              # one shard = sampling.shard_size touchdowns, ~1 s each on one core
    mem_mb: 2000
    runtime: 120
    cpus_per_task: 1
  aggregate_case:
    mem_mb: 2000
    runtime: 15
  case_statistics:
    mem_mb: 1500
    runtime: 10
  failure_models:
    mem_mb: 1000
    runtime: 10
  synthetic_site:
    mem_mb: 4000
    runtime: 20
  prepare_dtm:
    mem_mb: 4000
    runtime: 20
  characterize_site:           # numba moving-window fit; threads: terrain.threads
    mem_mb: 4000
    runtime: 30
  terrain_statistics:
    mem_mb: 4000
    runtime: 15
  illumination:
    mem_mb: 4000
    runtime: 20
  dispersion:                  # sparse HDA transition matrix on the landing-zone cells (8.3)
    mem_mb: 8000
    runtime: 60
  failure_maps:                # full-DTM rasters (5 x 5 km at 2 m: 6.25 Mpx x 12 layers)
    mem_mb: 8000
    runtime: 30
  safety:
    mem_mb: 6000
    runtime: 20

# Group short jobs: each SLURM job of group `shards` carries 10 simulate_shard jobs, each group
# job of `post` up to 50 statistics jobs with the failure model they feed. A group job requests
# the sum of cores/memory of the members that can run in parallel and the max runtime (the
# Snakemake grouping rules). A group job larger than a node pends forever
# (Reason=PartitionConfig), so run with `--cores <CPUs of one node>`: Snakemake then stacks the
# members in series until the group fits (docs/cluster.md).
groups:
  - simulate_shard=shards
  - case_statistics=post
  - failure_models=post
group-components:
  - shards=10
  - post=50
