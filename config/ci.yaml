# Tiny smoke case study for CI: every stage of the default case study, at a few samples and on a
# small synthetic site, so that one end-to-end run takes a few minutes on 2 cores.

run:
  case_study: ci-smoke
  seed: 7


# --- campaigns and statistics: a few samples of 3 cases (a smoke test, not statistics) ---
sampling:
  n_samples: 4
  shard_size: 4
  proposal: mixture        # the default proposal and box (docs/statistics.md, "Proposal")

analysis_groups:
  - {name: RLL-C40-R-L, lander: RLL, feature: C40, soil: R, gravity: L, slopes_deg: [20, 30],
     clearance_case: RLL-S00-F-S-L}

statistics:
  min_fit_points: 2

assessment:
  lander: RLL
  failure_models:
    instability: RLL-C40-R-L
    primary_stroke: RLL-C40-R-L
    secondary_compression: RLL-C40-R-L
    secondary_tension: RLL-C40-R-L
    ground_contact: RLL-C40-R-L
  plot_dpi: 80

# --- dispersion: Table 8-7 on 10 m cells (the 400 m CI zone: 1,600 nodes) ---
dispersion:
  cell_size: 10.0

# small synthetic site for CI: 800 x 800 m at 2 m/px (0.16 Mpx), 400 m landing zone
sites:
  ci-site:
    synthetic: {seed: 7, size: 800.0, pixel_size: 2.0, crater_max_diameter: 150.0}
    landing_zone: {size: 400.0}
    sun_azimuth: 143.3
    sun_elevation: 1.12

terrain:
  lander: RLL
  block_rows: 128
