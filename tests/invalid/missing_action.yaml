# missing-key: a rule without action.
extends: base/mini.yaml
rules:
  Ia_extra:
    source: {role: agonist, population: SN_Ia}
    target: {role: agonist, population: IN_Ia}
