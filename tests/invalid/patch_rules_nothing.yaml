# patch-selects-nothing: a rules glob that matches no rule.
extends: base/mini.yaml
patches:
  - op: scale
    rules: [Ia_mono, Ib_auto*]
    factor: 2.0
