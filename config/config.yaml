# Default case study: the Robotic Lunar Lander (thesis ch. 8, Tables 8-1, 8-2) at the embedded
# synthetic lunar south-polar site, with the HDA parameters of Table 8-7.
# Every key not given here takes its default from the schema (landsafe/*/config.py;
# `python -m landsafe.config --schema` prints it with units and descriptions).

run:
  case_study: rll-synthetic-south-pole
  seed: 20260101


# --- campaigns and statistics (docs/campaigns.md, docs/statistics.md) ---
# Sampling proposal (docs/statistics.md, "Proposal"): the defensive mixture
# q = alpha * (design GNC law cut to the box) + (1 - alpha) * uniform box. alpha = 0.7 and 450
# touchdowns per case: ESS/N = 0.74, w_max = 1.42 < 1/alpha, so a mode with no failure in a case
# has a 95 % bound of 1.42 (1 - 0.05^(1/450)) + 6e-5 (GNC mass outside the box) = 0.95 % <= 1 %.
# Larger alpha lowers w_max and raises the ESS but weakens the defence when gnc: below is changed
# (weights w' <= p' / ((1 - alpha) u)); smaller alpha needs more touchdowns (alpha 0.6: 500).
# The box is about +-4.5 sigma of each Gaussian law of Table 6-1 (Rayleigh v_h to 4.5 sigma), so
# the GNC mass outside it is 6e-5, not the 0.81 % of Table 6-1's own box (proposal: shell).
sampling:
  n_samples: 450
  shard_size: 45                  # 10 jobs per case (70 in all, 84 before): each job costs ~2.5 s CPU to start
  proposal: mixture
  alpha: 0.7
  ranges:
    v_vertical: [0.5, 3.5]
    v_horizontal: [0.0, 1.5]
    azimuth: [-180.0, 180.0]
    roll: [-180.0, 180.0]
    pitch: [-7.5, 7.5]
    yaw: [-7.5, 7.5]
  # design_gnc: the law the mixture draws from (default Table 6-1); part of the sampling, so
  # changing it re-simulates. The post-processing gnc: below only re-weights.

# GNC dispersion, Table 6-1 post-processing (m s-1, deg). Read by post-processing only:
# changing it re-weights the existing campaigns without re-running any simulation (6.3.1).
gnc:
  v_vertical: {distribution: normal, mean: 2.0, three_sigma: 1.0}
  v_horizontal: {distribution: rayleigh, three_sigma: 1.0}
  azimuth: {distribution: uniform, lower: -180.0, upper: 180.0}
  roll: {distribution: uniform, lower: -180.0, upper: 180.0}
  pitch: {distribution: normal, mean: 0.0, three_sigma: 5.0}
  yaw: {distribution: normal, mean: 0.0, three_sigma: 5.0}

# The Robotic Lunar Lander cases of thesis 8.2: the unresolved 4 m crater on rigid ground at
# 15-35 deg (8.2.1, 8.2.2) and the flat 0 deg cases on soft and rigid soil (8.2.3, Table 8-6).
analysis_groups:
  - {name: RLL-C40-R-L, lander: RLL, feature: C40, soil: R, gravity: L, slopes_deg: [15, 20, 25, 30, 35],
     clearance_case: RLL-S00-F-S-L}
  - {name: RLL-F-S-L, lander: RLL, feature: F, soil: S, gravity: L, slopes_deg: [0]}
  - {name: RLL-F-R-L, lander: RLL, feature: F, soil: R, gravity: L, slopes_deg: [0]}

statistics:
  confidence: 0.95
  bound_sample_size: event        # Clopper-Pearson on the event's n*; w_max (1-(1-c)^(1/N)) at zero failures
  failed_runs: count_as_failure
  instability_family: lognormal
  failure_model_bound: upper95    # qq95 only
  curve_fit: mle                  # P_fail(slope) by weighted MLE over the touchdowns (docs/statistics.md)

assessment:
  lander: RLL
  failure_models:                 # analysis group per failure mode (thesis 8.2)
    instability: RLL-C40-R-L      # lognormal P_fail(slope), Table 8-4
    primary_stroke: RLL-C40-R-L   # trends, Table 8-5
    secondary_compression: RLL-C40-R-L
    secondary_tension: RLL-C40-R-L
    ground_contact: RLL-C40-R-L   # its clearance_case RLL-S00-F-S-L, Table 8-6
  confidence: 0.95                # S_ub/S_lb of eq. 8.2 (one-sided t quantile)
  class_thresholds: [0.005, 0.010]  # Fig. 8-9 classes

# --- landing dispersion and HDA (docs/dispersion.md): Table 8-7, thesis 8.3 and Annex A5 ---
dispersion:
  cell_size: 5.0                    # m; the 1 x 1 km zone becomes 200 x 200 = 40,000 nodes
  ground_track_azimuth: 180.0       # deg, item 1: polar orbit, north to south
  aim_offset: [0.0, 0.0]            # m (east, north) from the zone centre, item 2
  along_track_3sigma: 360.0         # m, item 3
  cross_track_3sigma: 240.0         # m, item 4
  gates:                            # one high gate (items 5, 8, 10); add rows for eq. (7)
    - {altitude: 1000.0, lidar_fov: 20.0, camera_fov: 60.0, divert_range: 170.0}
  slope_error: 2.5                  # deg, item 6
  roughness_error: 0.35             # m, item 7
  illumination_error: 5.0           # DN, item 9
  score_weights: {slope: 0.25, roughness: 0.5, illumination: 0.25}   # eq. 8.10
  score_normalisation: per_term     # reading of eq. 8.10, docs/dispersion.md (joint = as printed)
  decision_method: exact            # greedy | exact | approximate | hybrid

# --- landing site and its characterisation (docs/terrain.md): thesis ch. 7, 8.1 ---
# A site is either the embedded synthetic south-polar site (`synthetic: {...}`, every key
# optional, defaults = 5 x 5 km at 2 m/px centred on Connecting Ridge of Table 8-3) or a user
# DTM: any GDAL raster with heights in m, square pixels and a CRS, e.g.
#   my-site:
#     dtm: data/my_site_dtm.tif            # GeoTIFF, PDS3 .LBL/.IMG or ISIS .cub
#     quality: data/my_site_quality.tif    # optional, Fig. 8-4 codes 0/1/2 on the same grid
#     illumination: data/my_site_nac.tif   # optional 8-bit image; default: computed from the DTM
#     landing_zone: {center: [-11435.6, -12388.8], size: 1000.0}
sites:
  synthetic-south-pole:
    synthetic: {seed: 20260101, size: 5000.0, pixel_size: 2.0}
    landing_zone: {size: 1000.0}     # m, 8.1: +-500 m about the nominal site (centre of the DTM)
    sun_azimuth: 143.3               # deg, 8.1 (CR, image M139817894L)
    sun_elevation: 1.12              # deg

terrain:
  lander: RLL                        # its pad circle d_FP = 5.6 m (Table 8-1) sets n = 3 at 2 m/px
  outlier_rejection: true
  outlier_threshold: 1.0             # |e_i| > 1 sigma_w (7.2); see docs/terrain.md
  block_rows: 512
  threads: 1
  quantile: 0.9                      # Fig. 7-15
