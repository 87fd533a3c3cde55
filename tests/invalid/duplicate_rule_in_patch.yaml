# duplicate-name: an add patch adds a rule whose name the spec already has.
extends: base/mini.yaml
patches:
  - op: add
    rules:
      Ia_mono:
        source: {role: agonist, population: SN_Ia}
        action: excite
        target: {role: agonist, population: IN_Ia}
