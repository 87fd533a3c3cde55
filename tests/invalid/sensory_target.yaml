# sensory-target: a rule that targets a sensory population.
extends: base/mini.yaml
rules:
  Ia_to_Ib:
    source: {role: agonist, population: SN_Ia}
    action: excite
    target:
      role: agonist
      population: SN_Ib
