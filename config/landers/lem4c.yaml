# LEM-4C: DLR/Airbus Lander Engineering Model, four legs, cantilever kinematics
# (thesis ch. 4.1, Fig. 4-1/4-2, Table 4-1; numerical model 3.3, Annex A2, Table 5-1).
# Schema: landsafe.lander.spec.LanderSpec. SI units throughout (m, kg, N, N/m, Pa, s); the
# only angle is in deg (key ends in _deg).
# Body frame (SPEC-INDEX, Fig. 4-2): origin = centre of the platform's lower baseplate,
# x up (thrust axis), y towards leg 1, z = x cross y. Leg i at azimuth (i-1)*90 deg from +y to +z.
#
# Derivation of dimensions the thesis leaves open (checked by tests/lander/test_mass_properties.py
# against Table 5-1's NUMERICAL column: m 310.9 kg, Ixx 146.1, Iyy = Izz 110.5 kg m2,
# x_COM 118 mm, x_gc 778 mm, d_LG 2388 mm):
#  * Masses: Annex A2 lists one of each element; the total 310.9 kg of Table 5-1 is reached
#    exactly with 4 legs x (leg tube 10.77 + primary strut 9.67 + 2 secondary struts 1.50 +
#    footpad 2.70) + platform 141.00 + centre mass 20.80 + FOUR trim masses 9.20 + gripper
#    flange 7.69 = 310.85 kg. Hence four trim (ballast) masses.
#  * Footprint: d_LG = 2388 mm (Table 5-1 numerical) -> pad joints at r = 1.194 m.
#  * Ground clearance: the belly is the lower baseplate (x = 0, origin of the frame), so
#    x_gc = 0.778 m puts the pad soles at x = -0.778 and, with the 40 mm pad hanging below
#    its joint, the pad joints at x = -0.738.
#  * Primary-strut attachment: top edge of the platform ring (x = 0.58 = platform length L,
#    r = 0.60 = R_a). Strut length to the pad joint: hypot(1.318, 0.594) = 1.4457 m; the
#    tubes (0.84 + 0.83 m) then overlap by 0.224 m, about the 0.231 m crush budget
#    (3 x 77 mm), so the piston stays guided over the full stroke.
#  * Secondary struts: member length = strut body 0.619 m (Annex A2) + bending rod ~0.135 m
#    (3.3.2.2) = 0.754 m. Platform ends on the baseplate rim (x = 0, r = 0.60); junction on
#    the upper tube 0.80 m from the attachment (40 mm above the tube's lower end, at the
#    guide bushing); the azimuth offset 52.64 deg then gives the 0.754 m member length.
#  * Centre mass (central tube with the clamping jaws) and gripper flange on the body axis,
#    the flange on top of the tube (x_flange = x_tube + 0.16 + 0.025), reachable through the
#    open top of the platform ring; trim masses are 40 mm plates lying on the baseplate
#    (x = 0.02). Their radius r_t and the tube height x_c are the two free numbers; the COM
#    condition x_COM = 0.118 m fixes x_c = 0.2855 m. With the plates inside the ring
#    (r_t <= 0.426 m for a 175 mm square at 45 deg) I_yy about the COM would be 103 kg m2
#    (-6.6 %); placing them on the baseplate rim outboard of the ring wall, one under each
#    leg (r_t = 0.6875 m = 0.60 + 0.175/2), gives Ixx 153.2 (+4.8 %, inside the measured
#    141.4 +17.3/-0 of Table 4-1) and Iyy = Izz 108.6 kg m2 (-1.7 %).
#    (Table 5-1's 110.5 may well be about the body origin: ours about the origin is 112.9.)
#  * h_COM on flat ground = 0.118 + 0.778 = 0.896 m. Note: the 52.5 deg of Table 5-6 note 1,
#    arctan(r_FP/h_COM), is the PHYSICAL model's value (arctan(1.2 / (0.806 + 0.115)) = 52.5);
#    for this numerical model arctan(1.194 / 0.896) = 53.1 deg.
name: LEM-4C
description: >-
  Lander Engineering Model, 4 legs, cantilever (thesis ch. 4, Annex A2, Tables 3-2, 3-3, 5-1).
kinematics: cantilever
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

reference:
  source: thesis Table 5-1, numerical model column
  mass: 310.9
  inertia: [146.1, 110.5, 110.5]
  com_height: 0.118
  com_reference: baseplate
  ground_clearance: 0.778
  footprint_diameter: 2.388
