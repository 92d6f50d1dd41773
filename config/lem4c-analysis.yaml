# The LEM-4C analysis plan of thesis 6.4, Table 6-7: four terrain cases at 0-25 deg slope in
# 5 deg steps, 300 samples each (24 cases, 7200 touchdown simulations; docs/campaigns.md):
#   snakemake --configfile config/lem4c-analysis.yaml --cores N
# Campaigns, per-case statistics and the four groups' failure models only: no site is assessed.

run:
  case_study: lem4c-analysis-plan
  seed: 20260101

landers:
  LEM-4C: config/landers/lem4c.yaml
  RLL: config/landers/rll.yaml

validation:
  enabled: false

# The thesis's practice for the Table 6-3 comparison (SPEC-INDEX "6.2 sampling and 6.10 bounds"):
# the uniform shell over Table 6-1's pre-processing ranges, and bounds on N (eq. 6.10).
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
  curve_fit: qq95          # Tables 6-4, 6-5: QQ regression on the per-case 95 % and nominal points (SPEC-INDEX)

analysis_groups:
  - {name: LEM-4C-F-R-L, lander: LEM-4C, feature: F, soil: R, gravity: L, slopes_deg: [0, 5, 10, 15, 20, 25]}
  - {name: LEM-4C-F-S-L, lander: LEM-4C, feature: F, soil: S, gravity: L, slopes_deg: [0, 5, 10, 15, 20, 25]}
  - {name: LEM-4C-B05-R-L, lander: LEM-4C, feature: B05, soil: R, gravity: L, slopes_deg: [0, 5, 10, 15, 20, 25],
     clearance_case: LEM-4C-S00-F-R-L}
  - {name: LEM-4C-C25-R-L, lander: LEM-4C, feature: C25, soil: R, gravity: L, slopes_deg: [0, 5, 10, 15, 20, 25],
     clearance_case: LEM-4C-S00-F-R-L}

# No landing site in this study; the failure models that a site assessment would use are named
# for completeness (the crater group, the most critical case of 6.4.1, as 8.2 does for the RLL).
assessment:
  lander: LEM-4C
  sites: []
  failure_models:
    instability: LEM-4C-C25-R-L
    ground_contact: LEM-4C-C25-R-L
    primary_stroke: LEM-4C-C25-R-L
    secondary_compression: LEM-4C-C25-R-L
    secondary_tension: LEM-4C-C25-R-L
