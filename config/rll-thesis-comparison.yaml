# The RLL cases of thesis 8.2 (Tables 8-4, 8-5, 8-6) in the thesis's own practice, for comparison
# with its tables (SPEC-INDEX "6.2 sampling and 6.10 bounds": thesis comparisons use the uniform
# shell and bounds on N): the default case study's analysis groups, 300 samples per case on the
# shell over Table 6-1's box, QQ regression on the per-case points (Tables 8-4, 8-5).
#   snakemake --configfile config/rll-thesis-comparison.yaml --cores N
# Campaigns, per-case statistics and the groups' failure models only: no site is assessed.

run:
  case_study: rll-thesis-comparison
  seed: 20260101

validation:
  enabled: false

sampling:
  n_samples: 300
  shard_size: 25
  proposal: shell
  ranges:
    v_vertical: [1.0, 3.0]
    v_horizontal: [0.0, 1.5]
    azimuth: [-180.0, 180.0]
    roll: [-180.0, 180.0]
    pitch: [-5.0, 5.0]
    yaw: [-5.0, 5.0]

statistics:
  bound_sample_size: n
  curve_fit: qq95

analysis_groups:
  - {name: RLL-C40-R-L, lander: RLL, feature: C40, soil: R, gravity: L, slopes_deg: [15, 20, 25, 30, 35],
     clearance_case: RLL-S00-F-S-L}
  - {name: RLL-F-S-L, lander: RLL, feature: F, soil: S, gravity: L, slopes_deg: [0]}
  - {name: RLL-F-R-L, lander: RLL, feature: F, soil: R, gravity: L, slopes_deg: [0]}

assessment:
  lander: RLL
  sites: []
