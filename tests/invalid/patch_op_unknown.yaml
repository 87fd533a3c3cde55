# bad-value: a patch op that does not exist.
extends: base/mini.yaml
patches:
  - op: multiply
    rules: [Ia_mono]
