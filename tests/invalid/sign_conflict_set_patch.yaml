# sign-conflict: a set patch gives an inhibitory rule a positive prior.
extends: base/mini.yaml
patches:
  - op: set
    rules: [Ia_recip]
    prior: 0.5~0.1<0,2>
