# bad-value: a rule endpoint role that does not exist.
extends: base/mini.yaml
rules:
  Ia_recip:
    target:
      role: antagonists
      population: MN
