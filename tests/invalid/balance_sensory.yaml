# bad-value: the balance PD output is added to a sensory population (it needs the motor one).
extends: base/mini.yaml
balance:
  population: SN_Ib
