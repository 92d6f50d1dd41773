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
#  * Load-limiter design rule (SPEC-INDEX, binding): at primary crush onset under a vertical pad
#    load the secondary tension is at most 0.9 x its yield (LEM-4C 0.86). Checked by
#    `python -m landsafe.lander.leg_statics config/landers/rll.yaml` (test: tests/lander).
#    Moment balance about the primary joint h for a vertical pad force F: the struts' moment,
#    at most 2 t d (d = junction distance, lever at most d), must equal F (r_FP - r_h); the
#    honeycomb sees F cos(tilt). So at crush (F cos(tilt) = 7.5 kN) and any secondary layout
#        ratio >= (r_FP - r_h) 7.5 kN / (2 d cos(tilt) 3.5 kN).
#    The junction is on the upper tube (cantilever): d <= 2.03 - 0.04 m collar margin (as
#    LEM) = 1.99 m. With the primary strut on the platform's top edge (r_h = 1.28 m, tilt
#    32.9 deg; the former reading) the bound is 0.97 > 0.9: no junction or azimuth can meet
#    the rule there (the former layout gave 1.51). The primary attachment therefore sits on
#    an outrigger of the top deck (the Annex A2 'Platform' is a smeared mass-equivalent solid,
#    rho_eff 71 kg/m3, not the structure's outline; Fig. 8-1 gives no attachment dimension).
#  * Chosen: primary attachment at the top deck, x = 1.658, r_h = 1.650 m; junction on the
#    upper tube 1.880 m from it (0.15 m above the tube's lower end); secondary struts from the
#    lower platform rim (x = 0, r = 1.248). Their member = body 1.24 m (Annex A2) + bending rod
#    0.135 m (LEM, 3.3.2.2) = 1.375 m fixes the azimuth offset: 20.28 deg (LEM 52.6 deg at the
#    baseplate). Leg statics: tilt 26.0 deg, primary 0.898 F, secondaries 0.363 F each ->
#    3.03 kN at crush = 0.87 x 3.5 kN.
#    Smallest attachment radius with margin found by a sweep over (r_h, d, r_s) with the member
#    length held: r_h ~1.6 m is the limit at d = 1.99 m (0.90); r_h = 1.65 m with d = 1.88 m
#    leaves margin and a wider strut pair than d = 1.99 m would.
#  * I_xx (yaw, about the vertical axis) and the platform radius. The legs on the outrigger add
#    about 27 kg m2 to I_xx against a platform-edge layout: with Annex A2's platform as given
#    (R_a 1.280 m, I_xx 494 kg m2) the lander has I_xx = 754 kg m2, +7.7 % of Table 8-1's ~700
#    (ESA 2008; Annex A2's own bodies give >= ~727 with any leg layout, because the 604 kg
#    platform alone is 494 and the pads at r = 2.8 m add 47). Every layout that meets the rule
#    with that platform has I_xx >= ~742 (sweep over r_h 1.2-1.65 m, attachment heights
#    1.0-2.2 m, d 1.2-1.99 m, r_s 1.0-1.5 m, secondary base heights -0.3-1.2 m). Table 8-1 and
#    Annex A2 both hold to 5 % only with the smeared platform (rho_eff 71 kg/m3, a
#    mass-equivalent solid, not an outline) slightly narrower: R_a = 1.248 m (-2.5 %; its
#    I_xx 470.4 = -4.8 % of Annex A2's 494, I_yy 373.5 = -3.0 % of 385). Then I_xx = 729.1
#    (+4.2 %), with mass, I_yy, I_zz, h_COM, d_FP and clearance exact. The footprint is left
#    exact on purpose: d_FP sets the tip-over lever, I_xx only the yaw response.
#  * Platform height above ground b (pad soles at x = -b) and trim-mass height x_t are then fixed
#    by h_COM = 1.820 m and Iyy = 1000 kg m2: b = 0.735 m, x_t = 3.069 m. So the soles are at
#    x = -0.735, the pad joints at -0.695; the strut (attachment to pad joint) is 2.619 m and
#    the tubes (2.03 + 1.07 m) overlap by 0.481 m >= the 0.280 m stroke. The 100 kg trim mass
#    stands for the upper structure (payload, mast, solar array) that the annex does not list:
#    its centre is 1.41 m above the platform top.
#  * Design ground clearance 0.630 m: the belly envelope (engine nozzle exit plane, radius 0.8 m)
#    lies 0.105 m below the platform cylinder, at x = -0.735 + 0.630 = -0.105.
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
  - name: platform            # Annex A2 'Platform': solid cylinder (R_i = 0) about x, R_a trimmed
    shape: tube
    mass: 604.0
    outer_radius: 1.248       # m: Annex A2 R_a 1.280 - 2.5 % (I_xx, header)
    inner_radius: 0.0
    length: 1.658
    positions: [[0.829, 0.0, 0.0]]
  - name: trim_mass           # Annex A2 'Trim Mass': solid cylinder on the axis
    shape: tube
    mass: 100.0
    outer_radius: 0.250
    inner_radius: 0.0
    length: 0.500
    positions: [[3.069, 0.0, 0.0]]   # derived from h_COM = 1.82 m and I_yy (header)

leg:
  primary_attachment: {height: 1.658, radial: 1.650}   # m: top-level outrigger, load-limiter rule (header)
  footpad_joint: {height: -0.695, radial: 2.800}       # m: d_FP = 5.6 m, soles at x = -0.735
  upper_tube: {outer_radius: 0.043, inner_radius: 0.035, length: 2.030, mass: 4.60}   # Annex A2 'Leg'
  lower_tube: {outer_radius: 0.035, inner_radius: 0.025, length: 1.070, mass: 4.10}   # Annex A2 'Primary Strut'
  secondary_attachment: {height: 0.0, radial: 1.248, azimuth_offset_deg: 20.28}
  junction_distance: 1.880    # m from the primary attachment, on the upper tube (header)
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

belly: {height: -0.105, radius: 0.800}

engine: {enabled: false}      # eq. 3.9 available; off by default

reference:
  source: thesis Table 8-1
  mass: 750.0
  inertia: [700.0, 1000.0, 1000.0]
  com_height: 1.820
  com_reference: ground
  ground_clearance: 0.630
  footprint_diameter: 5.600
