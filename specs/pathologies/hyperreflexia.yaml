# Hyperreflexia (spasticity) on both legs: the monosynaptic Ia stretch reflex scaled up and the
# reciprocal Ia inhibition of antagonists weakened, as Di Russo et al. 2023 discuss. The gains
# are fixed multipliers on top of the optimized weights, so a published parameter set (spinal.par)
# still loads and the pathology is the only change.
extends: ../networks/dirusso2023.yaml
name: dirusso2023_hyperreflexia
description: Ia excitation x3, reciprocal Ia inhibition x0.25.
patches:
  - op: scale
    rules: [Ia_monosynaptic]
    factor: 3.0
    note: exaggerated stretch reflex
  - op: scale
    rules: [Ia_reciprocal_*]          # Ia_reciprocal_IN and Ia_reciprocal_MN
    factor: 0.25
    note: weakened reciprocal inhibition
