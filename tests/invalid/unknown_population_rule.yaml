# unknown-population: a rule source population that is not defined.
extends: base/mini.yaml
rules:
  Ia_to_IN:
    source:
      role: agonist
      population: SN_II
