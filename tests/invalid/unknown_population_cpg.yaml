# unknown-population: the CPG weights target a population that is not defined.
extends: base/mini.yaml
cpg:
  weights:
    population: MNX
