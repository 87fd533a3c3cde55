# wrong-type: share_parameters must be a boolean.
extends: base/mini.yaml
sides:
  share_parameters: both
