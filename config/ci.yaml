# Tiny smoke case study for CI: every stage of the default case study, at a few samples and on a
# small synthetic site, so that one end-to-end run takes a few minutes on 2 cores.

run:
  case_study: ci-smoke
  seed: 7

landers:
  LEM-4C: config/landers/lem4c.yaml
  RLL: config/landers/rll.yaml

validation:
  enabled: false
