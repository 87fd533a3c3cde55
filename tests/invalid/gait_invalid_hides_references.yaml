# An invalid gait: block and a misspelt antagonist: both must be reported in one run.
extends: base/mini.yaml
gait:
  leg_length: -1
muscles:
  vasti:
    antagonists: [hamstrings, rect_fem]
