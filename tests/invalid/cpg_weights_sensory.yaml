# sensory-target: the CPG pattern weights target a sensory population (no synaptic_input).
extends: base/mini.yaml
cpg:
  weights:
    population: SN_Ia
