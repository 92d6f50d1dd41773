# Default case study: the Robotic Lunar Lander (thesis ch. 8, Tables 8-1, 8-2) at the embedded
# synthetic lunar south-polar site, with the HDA parameters of Table 8-7.
# Every key not given here takes its default from the schema (landsafe/*/config.py;
# `python -m landsafe.config --schema` prints it with units and descriptions).

run:
  case_study: rll-synthetic-south-pole
  seed: 20260101

landers:
  LEM-4C: config/landers/lem4c.yaml
  RLL: config/landers/rll.yaml
