"""Configuration of the touchdown simulation and of the LEM-4C validation stage.

Every key has a default, a unit and a description (``landsafe.schema.field``). The numerical
defaults were chosen by the convergence study in ``tests/touchdown/test_convergence.py`` and
``docs/touchdown.md`` (halving ``dt`` changes peak strokes, min d_stab and min clearance by < 3 %).
"""

from __future__ import annotations

from typing import Literal

from landsafe.schema import StrictModel, field


class TouchdownConfig(StrictModel):
    """Numerical settings of one touchdown simulation (thesis ch. 3; docs/touchdown.md)."""

    engine: Literal["compiled", "drake"] = field(
        "compiled", unit="1",
        description="Simulation engine: 'compiled' (the numba step loop of simulate.py, fast) or 'drake' "
                    "(Drake's Simulator on a discrete SAP MultibodyPlant with footpad bodies and Drake "
                    "contact geometry, the independent cross-check; rigid planes and the drop-test kerb "
                    "only; docs/touchdown.md 'The Drake engine').")
    drake_time_step: float = field(2.5e-4, unit="s",
                                   description="Fixed time step of the discrete Drake plant (engine 'drake'; "
                                               "convergence in docs/touchdown.md 'The Drake engine').",
                                   gt=0, le=2e-3)

    t_max: float = field(5.0, unit="s", description="Simulated time after first contact at which a run stops.", gt=0)
    dt: float = field(5.0e-4, unit="s",
                      description="Fixed time step of the linearly implicit integrator; halving it changes "
                                  "peak strokes, min d_stab and min d_gc by < 3 % (convergence study, "
                                  "docs/touchdown.md); 1e-3 halves the cost at ~4 % on peak strokes.",
                      gt=0, le=1e-2)
    theta: float = field(0.6, unit="1",
                         description="Implicitness of the theta-method integrator: 0.5 = trapezoidal "
                                     "(energy-conserving; verification), 1 = linearly implicit Euler (strongest "
                                     "numerical damping). 0.6 (default) still damps the unresolved pad/contact "
                                     "modes (amplification -0.67 per step at high frequency) while its first-order "
                                     "error is a fifth of Euler's: halving dt changes the study's measures by "
                                     "< 2 % (docs/touchdown.md).", ge=0.5, le=1.0)
    initial_gap: float = field(1.0e-3, unit="m",
                               description="Clearance of the lowest footpad sole above the terrain at t = 0 "
                                           "(first contact follows within a few steps).", ge=0, le=0.5)
    contact_stiffness: float = field(2.0e7, unit="N m-1",
                                     description="Penalty stiffness of the footpad on rigid ground and on the "
                                                 "obstacle face (eq. 3.2 gives 2.4e10; SPEC-INDEX allows >= 10 x "
                                                 "k_ps = 1.9e7; sensitivity in docs/touchdown.md).", gt=0)
    contact_damping_ratio: float = field(0.2, unit="1",
                                         description="Damping of the rigid contact as a fraction of critical "
                                                     "for the lower strut + pad mass.", ge=0)
    strut_damping_ratio: float = field(0.05, unit="1",
                                       description="Structural damping of the loaded honeycomb stack as a fraction "
                                                   "of critical for k_ps and the lower strut + pad mass (reading: "
                                                   "suppresses pad rattle; docs/touchdown.md).", ge=0)
    friction_stiffness: float = field(1.0e7, unit="N m-1",
                                      description="Tangential stick stiffness of the elastic-plastic Coulomb "
                                                  "friction (eq. 3.3 with true stiction).", gt=0)
    strut_friction: bool = field(True, unit="1", description="Coulomb friction in the telescoping primary strut "
                                                             "(eq. 3.8, mu_PS = 0.35).")
    v_reg: float = field(1.0e-3, unit="m s-1",
                         description="Regularisation velocity of sgn() in the strut friction (eq. 3.8).", gt=0)
    rest_speed: float = field(0.01, unit="m s-1",
                              description="At rest: every body point slower than this (with rest_rate) ...", gt=0)
    rest_rate: float = field(0.02, unit="rad s-1", description="... and the platform rate below this ...", gt=0)
    rest_hold: float = field(0.1, unit="s", description="... for this long; the run then stops.", gt=0)
    acceleration_filter: float = field(5.0e-3, unit="s",
                                       description="Time constant of the first-order low-pass applied to the "
                                                   "platform acceleration before its peak is taken.", gt=0)
    record_every: int = field(2, unit="1", description="With record=True keep every n-th step.", ge=1)


class ValidationConfig(StrictModel):
    """The LEM-4C drop-test validation stage (thesis ch. 4-5, Table 4-2)."""

    enabled: bool = field(True, unit="1", description="Build results/validation/lem4c/ in `rule all`.")
    lander: str = field("LEM-4C", unit="1", description="Key in `landers` of the lander to validate.")
    tests: list[Literal[1, 2, 3, 4]] = field(lambda: [1, 2, 3, 4], unit="1",
                                             description="Drop tests of Table 4-2 to simulate.")
    gravity: Literal["E", "L"] = field("E", unit="1", description="Gravity code of the drop tests (Earth, 4.2).")
    mu_ramp: float = field(0.5, unit="1",
                           description="Pad friction on the tilted ramp (tests 1-3): not stated in the thesis; "
                                       "reading 0.5 (> tan 20 deg, as the landers of tests 1 and 3 come to rest "
                                       "on the ramp; sensitivity in docs/touchdown.md).", ge=0)
    mu_oiled_steel: float = field(0.2, unit="1",
                                  description="Pad friction on the oiled steel plate of test 4: not stated in "
                                              "the thesis; boundary-lubricated steel/aluminium is 0.1-0.2, and "
                                              "0.2 reproduces the reported secondary tension (docs/touchdown.md).",
                                  ge=0)
    obstacle_height: float = field(0.05, unit="m",
                                   description="Height of the concrete obstacle face above the ramp (calibrated "
                                               "reading, docs/touchdown.md 'The kerb where the leading pads land': "
                                               "with 0.05 m the leading pads of tests 2 and 3 touch it at their "
                                               "landing on both engines; a 0.1-0.2 m face catches their 1.5-3 cm "
                                               "sway on its top edge unless it stands that far downhill).", gt=0)
    obstacle_depth: float = field(0.30, unit="m",
                                  description="Extent of the concrete block along the ramp downhill of its face "
                                              "(reading: a kerb; 4.3 / Fig. 4-5 give no dimensions).", gt=0)
    obstacle_offset: float = field(0.0, unit="m",
                                   description="Along-ramp offset of the obstacle face from the leading pads' rims "
                                               "where they first touch the ramp (found by a first pass without "
                                               "the obstacle; + downhill). 0: they touch down into it (SPEC-INDEX "
                                               "'The drop-test obstacle'; calibrated reading).")
    t_max: float = field(1.5, unit="s", description="Simulated time of each drop test.", gt=0)
    measured_dir: str = field("", unit="1",
                              description="Optional folder with measured time series test{n}.csv to score "
                                          "with eq. 5.1/5.2 ('' = none).")
