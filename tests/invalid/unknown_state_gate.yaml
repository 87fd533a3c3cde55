# unknown-state: a balance gate state that is not registered.
extends: base/mini.yaml
balance:
  gate: [EarlyStance, MidStance]
