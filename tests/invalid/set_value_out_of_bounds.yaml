# bad-value: a set patch gives a parameter an initial value outside its bounds.
extends: base/mini.yaml
patches:
  - op: set
    parameters: [phase_oscillator.omega]
    value: 9.0
