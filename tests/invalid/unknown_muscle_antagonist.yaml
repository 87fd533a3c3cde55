# unknown-muscle: an antagonist that is not defined.
extends: base/mini.yaml
muscles:
  vasti:
    antagonists: [hamstrings, rect_fem]
