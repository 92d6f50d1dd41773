# LEM-4IT: the four-legged inverted-tripod variant of the Lander Engineering Model (thesis
# Fig. 4-1, Fig. 2-2 right: the secondary struts attach to the moving LOWER tube of the
# primary strut). No data in the thesis beyond Fig. 2-2; derived from lem4c.yaml (see its
# header for all LEM-4C derivations) with these changes:
#  * kinematics inverted_tripod; the secondary struts meet the lower tube 0.15 m above the
#    footpad joint (near the pad, as on Viking, Fig. 2-6) and leave the baseplate rim at
#    +-45 deg: member length 1.0212 m (computed);
#  * secondary strut body = member length - 0.135 m bending rod = 0.886 m, same tube section
#    as the LEM-4C strut, mass scaled with length: 1.50 kg x 0.886/0.619 = 2.148 kg each;
#  * the longer struts change the mass properties (m = 316.0 kg, computed in tests/lander);
#    the bending-rod absorber and its limits are those of the LEM-4C (Table 3-3).
# Schema: landsafe.lander.spec.LanderSpec; SI units; frame as in lem4c.yaml.
name: LEM-4IT
description: >-
  Lander Engineering Model variant, 4 legs, inverted tripod (derived from the LEM-4C, see header).
kinematics: inverted_tripod
n_legs: 4

platform:
  - name: platform            # Annex A2 'Platform': ring wall + baseplate, tube about x
    shape: tube
    mass: 141.00              # kg
    outer_radius: 0.600       # m  R_a
    inner_radius: 0.550       # m  R_i
    length: 0.580             # m  L, from the baseplate (x = 0) up
    positions: [[0.290, 0.0, 0.0]]
  - name: center_mass         # Annex A2 'Center Mass': central tube with clamping jaws
    shape: tube
    mass: 20.80
    outer_radius: 0.093
    inner_radius: 0.068
    length: 0.320
    positions: [[0.2855, 0.0, 0.0]]      # derived: x_COM = 0.118 m (see header)
  - name: trim_mass           # Annex A2 'Trim Mass' x 4 (see header), 40 x 175 x 175 mm
    shape: cuboid
    mass: 9.20                # kg each
    length: 0.040             # m along x
    width: 0.175              # m along y
    height: 0.175             # m along z
    positions:                # on the baseplate rim, one under each leg, r = 0.6875 m
      - [0.020, 0.6875, 0.0]
      - [0.020, 0.0, 0.6875]
      - [0.020, -0.6875, 0.0]
      - [0.020, 0.0, -0.6875]
  - name: gripper_flange      # Annex A2 'Gripper Flange', 50 x 100 x 215 mm, on the centre tube
    shape: cuboid
    mass: 7.69
    length: 0.050
    width: 0.100
    height: 0.215
    positions: [[0.4705, 0.0, 0.0]]     # x_c + 0.32/2 + 0.05/2

leg:
  primary_attachment: {height: 0.580, radial: 0.600}   # m: top edge of the platform ring
  footpad_joint: {height: -0.738, radial: 1.194}       # m: d_LG = 2388 mm, x_gc = 778 mm
  upper_tube: {outer_radius: 0.040, inner_radius: 0.035, length: 0.840, mass: 10.77}   # Annex A2 'Leg'
  lower_tube: {outer_radius: 0.034, inner_radius: 0.025, length: 0.830, mass: 9.67}    # Annex A2 'Primary Strut'
  secondary_attachment: {height: 0.0, radial: 0.600, azimuth_offset_deg: 45.0}         # baseplate rim
  junction_distance: 0.150    # m above the footpad joint, on the lower tube
  secondary_tube: {outer_radius: 0.017, inner_radius: 0.013, length: 0.886, mass: 2.148} # scaled, see header
  footpad:
    radius: 0.150             # m  (300 mm pad, Annex A2 R_a)
    thickness: 0.040          # m
    mass: 2.70                # kg
    youngs_modulus: 70.0e9    # Pa, aluminium alloy (eq. 3.2; material not stated: reading)
    poisson_ratio: 0.33
    friction_rigid: 0.5       # mu_R pad on rock/concrete (eq. 3.3); no value in the thesis: reading 0.5
    friction_soil: 0.5        # pad on soil (3.3.2.3 "similar to eq. 3.3"); no value given: reading 0.5

primary_absorber:             # 3.3.2.1, Table 3-2, Fig. 3-2
  stiffness: 1.91e6           # N/m  k_ps of the combined stages
  friction: 0.35              # mu_PS guide bushing (eq. 3.8, 3.3.2.4)
  stages:                     # F_lim [N], crush stroke [m]; energies 285 / 530 / 840 J
    - {limit_force: 3700.0, stroke: 0.077}
    - {limit_force: 6900.0, stroke: 0.077}
    - {limit_force: 10900.0, stroke: 0.077}

secondary_absorber:           # 3.3.2.2, Table 3-3 (kN, m -> N, m); p = plastic stroke [m]
  stiffness: 350.0e3          # N/m  "k_ss = 350 N/m" read as 350 kN/m (SPEC-INDEX)
  tension_a: 920.0            # N    F_t = 0.92 kN exp(42.0 p) + 2 kN
  tension_b: 42.0             # 1/m
  tension_c: 2000.0           # N
  compression_a: 2800.0       # N    |F_c| = 2.8 kN exp(-0.61 p)
  compression_b: -0.61        # 1/m

limits:                       # 3.4.3, Tables 3-2 / 3-3
  primary_stroke: 0.231       # m  3 stages x 77 mm
  secondary_tension: 0.030    # m
  secondary_compression: 0.070  # m

belly: {height: 0.0, radius: 0.600}   # lower baseplate = lowest structural part (Table 4-1 x_gc)

engine: {enabled: false}      # eq. 3.9; drop tests are unpropelled (3.3.2.5)
