# A typo'd top-level key and a misspelt antagonist: both must be reported in one run.
extends: base/mini.yaml
nmae: typo
muscles:
  vasti:
    antagonists: [hamstrings, rect_fem]
