# Several independent errors in one file: `netspec check` must report all of them.
extends: base/mini.yaml
muscles:
  tib_ant:
    dealy: 0.03
  vasti:
    antagonists: [hamstrings, rect_fem]
rules:
  Ia_mono:
    action: excites
  Ia_to_IN:
    source:
      role: agonist
      population: SN_II
balance:
  gate: [EarlyStance, MidStance]
