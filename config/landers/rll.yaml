# RLL: Robotic Lunar Lander (ESA/Airbus "European Lunar Lander" Phase B1), four legs, cantilever,
# the LEM-4C topology up-scaled (thesis 8.1, Fig. 8-1, Tables 8-1 and 8-2, Annex A2).
# Schema: landsafe.lander.spec.LanderSpec. SI units (m, kg, N, N/m, s; angles in deg, key _deg).
# Body frame as for the LEM (SPEC-INDEX): origin = centre of the platform's lower face, x up,
# y towards leg 1, legs at 0/90/180/270 deg.
#
# Table 8-1 targets (checked by tests/lander/test_mass_properties.py): m 750 kg, Ixx ~700,
# Iyy = Izz ~1000 kg m2, d_FP 5600 mm, h_COM 1820 mm above ground, design clearance 630 mm.
# Derivation of what the thesis leaves open:
#  * Masses: Annex A2 bodies, 4 legs x (4.60 + 4.10 + 2 x 0.65 + 1.50) + platform 604 + trim 100
#    = 750.0 kg exactly (one trim mass, two secondary struts per leg).
#  * Footprint 5.6 m -> pad joints at r = 2.80 m.
#  * Primary attachment at the top edge of the platform cylinder (x = 1.658 = L, r = 1.28 = R_a),
#    as on the LEM-4C.
#  * Platform height above ground b (pad soles at x = -b) and trim-mass height x_t are fixed by
#    h_COM = 1.820 m and Iyy = 1000 kg m2: b = 0.732 m, x_t = 3.079 m. So the soles are at
#    x = -0.732, the pad joints at -0.692; the strut (attachment to pad joint) is 2.799 m and
#    the tubes (2.03 + 1.07 m) overlap by 0.301 m >= the 0.280 m stroke. The 100 kg trim mass
#    stands for the upper structure (payload, mast, solar array) that the annex does not list:
#    its centre is 1.42 m above the platform top. Ixx then is 727 kg m2 (+3.9 % of ~700).
#  * Design ground clearance 0.630 m: the belly envelope (engine nozzle exit plane, radius 0.8 m)
#    lies 0.102 m below the platform cylinder, at x = -0.732 + 0.630 = -0.102.
#  * Secondary struts: member = body 1.24 m (Annex A2) + bending rod 0.135 m (LEM, 3.3.2.2)
#    = 1.375 m, from the lower platform rim (x = 0, r = 1.28) to the upper tube 1.60 m from the
#    attachment; azimuth offset 35.75 deg gives the 1.375 m.
#  * Absorbers (Table 8-2): primary one stage 7.5 kN over 280 mm (2.10 kJ). k_ps is not given:
#    we keep the LEM's elastic deflection at crush onset (3.7 kN / 1.91 MN/m = 1.94 mm):
#    k_ps = 7.5 kN / 1.937 mm = 3.87 MN/m. Secondary: Table 8-2 laws; k_ss is not given: with
#    the LEM's 350 kN/m the quasi-static tension energy to 50 mm would be 195 J (-19 % of 0.24
#    kJ); k_ss = 1.0 MN/m gives 232 J (-3 %) in tension and 465 J (-5 %) to 140 mm in
#    compression (0.49 kJ), so 1.0 MN/m is used (test: tests/touchdown/test_force_laws_bending_rod.py).
name: RLL
description: >-
  Robotic Lunar Lander, 4 legs, cantilever (thesis ch. 8, Tables 8-1, 8-2, Annex A2).
kinematics: cantilever
n_legs: 4

platform:
  - name: platform            # Annex A2 'Platform': solid cylinder (R_i = 0) about x
    shape: tube
    mass: 604.0
    outer_radius: 1.280
    inner_radius: 0.0
    length: 1.658
    positions: [[0.829, 0.0, 0.0]]
  - name: trim_mass           # Annex A2 'Trim Mass': solid cylinder on the axis
    shape: tube
    mass: 100.0
    outer_radius: 0.250
    inner_radius: 0.0
    length: 0.500
    positions: [[3.079, 0.0, 0.0]]   # derived from h_COM = 1.82 m (see header)

leg:
  primary_attachment: {height: 1.658, radial: 1.280}   # m: top edge of the platform
  footpad_joint: {height: -0.692, radial: 2.800}       # m: d_FP = 5.6 m, soles at x = -0.732
  upper_tube: {outer_radius: 0.043, inner_radius: 0.035, length: 2.030, mass: 4.60}   # Annex A2 'Leg'
  lower_tube: {outer_radius: 0.035, inner_radius: 0.025, length: 1.070, mass: 4.10}   # Annex A2 'Primary Strut'
  secondary_attachment: {height: 0.0, radial: 1.280, azimuth_offset_deg: 35.75}
  junction_distance: 1.600    # m from the primary attachment, on the upper tube
  secondary_tube: {outer_radius: 0.025, inner_radius: 0.020, length: 1.240, mass: 0.65}
  footpad:
    radius: 0.175             # m (350 mm pad)
    thickness: 0.040
    mass: 1.50
    youngs_modulus: 70.0e9    # Pa, aluminium alloy (reading)
    poisson_ratio: 0.33
    friction_rigid: 0.5       # mu_R (eq. 3.3); no value in the thesis: reading 0.5
    friction_soil: 0.5        # pad on soil; no value in the thesis: reading 0.5

primary_absorber:             # Table 8-2
  stiffness: 3.87e6           # N/m, derived (header)
  friction: 0.35              # mu_PS as LEM (3.3.2.4)
  stages:
    - {limit_force: 7500.0, stroke: 0.280}

secondary_absorber:           # Table 8-2 (kN, m -> N, m); p = plastic stroke [m]
  stiffness: 1.0e6            # N/m, derived (header)
  tension_a: 1000.0           # N   F_t = 1 kN exp(35.0 p) + 2.5 kN
  tension_b: 35.0             # 1/m
  tension_c: 2500.0           # N
  compression_a: 3500.0       # N   |F_c| = 3.5 kN exp(-0.6 p)
  compression_b: -0.6         # 1/m

limits:                       # Table 8-2 max. strokes
  primary_stroke: 0.280
  secondary_tension: 0.050
  secondary_compression: 0.140

belly: {height: -0.102, radius: 0.800}

engine: {enabled: false}      # eq. 3.9 available; off by default

reference:
  source: thesis Table 8-1
  mass: 750.0
  inertia: [700.0, 1000.0, 1000.0]
  com_height: 1.820
  com_reference: ground
  ground_clearance: 0.630
  footprint_diameter: 5.600
