# LEM-3C: the three-legged cantilever variant of the Lander Engineering Model (thesis Fig. 4-1:
# "LEM variants: 3 and 4 legs, inverted tripod (IT) and cantilever (C)"). The thesis gives
# data for the LEM-4C only; this variant re-uses every LEM-4C component, geometry and absorber
# (see lem4c.yaml for all derivations) with three legs at 0/120/240 deg. Differences:
#  * the 36.8 kg of ballast is kept and spread over three plates of 12.2667 kg, one under each
#    leg (r = 0.6875 m), so the platform is the LEM-4C platform;
#  * one leg (26.14 kg) fewer: m = 284.71 kg, x_COM = 0.1416 m (h_COM = 0.920 m),
#    Ixx = 131.0, Iyy = Izz = 91.9 kg m2 (computed, tests/lander);
#  * the secondary-strut azimuth offset (52.64 deg) is unchanged: it follows from the in-plane
#    leg geometry and the 0.754 m member length alone.
# Schema: landsafe.lander.spec.LanderSpec; SI units; frame as in lem4c.yaml.
name: LEM-3C
description: >-
  Lander Engineering Model variant, 3 legs, cantilever (components of the LEM-4C, see header).
kinematics: cantilever
n_legs: 3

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
  - name: trim_mass           # the LEM-4C ballast (4 x 9.2 kg) as 3 plates, one under each leg
    shape: cuboid
    mass: 12.2667             # kg each (36.8 / 3)
    length: 0.040
    width: 0.175
    height: 0.175
    positions:
      - [0.020, 0.6875, 0.0]
      - [0.020, -0.34375, 0.595392]
      - [0.020, -0.34375, -0.595392]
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
  secondary_attachment: {height: 0.0, radial: 0.600, azimuth_offset_deg: 52.64}        # baseplate rim
  junction_distance: 0.800    # m from the primary attachment, on the upper tube
  secondary_tube: {outer_radius: 0.017, inner_radius: 0.013, length: 0.619, mass: 1.50} # Annex A2, each of 2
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
