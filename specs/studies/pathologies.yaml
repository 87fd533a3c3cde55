# The paper's ablations and the common pathologies, acute (a replay) and adapted (a re-optimization
# from the healthy solution), on the paper's plant with its stability objective (docs/studies.md).
# The network variants are specs/pathologies/native/: each lesion on the scenario's own circuit.
#   netspec study specs/studies/pathologies.yaml --out results/studies/pathologies [--resume]
netspec: 1
kind: study
name: pathologies
description: ablations (no CPG, hip-only CPG), hyperreflexia on both legs and on the right, loss of reciprocal
  inhibition, no Renshaw cells, right plantarflexor weakness and a right soleus contracture
scenario: ../scenarios/dirusso2023_native_stability.yaml
backend: compiled
params:
  healthy: ../../results/native_stability/best.par
variants:
  - {name: healthy}
  - {name: no_cpg, network: ../pathologies/native/no_cpg.yaml}
  - {name: hip_cpg_only, network: ../pathologies/native/hip_cpg_only.yaml}
  - {name: hyperreflexia, network: ../pathologies/native/hyperreflexia.yaml}
  - {name: hyperreflexia_right, network: ../pathologies/native/hyperreflexia_right.yaml}
  - {name: reciprocal_inhibition_loss, network: ../pathologies/native/reciprocal_inhibition_loss.yaml}
  - {name: no_renshaw, network: ../pathologies/native/no_renshaw.yaml}
  - {name: plantarflexor_weakness, plant: ../pathologies/plants/plantar_flexor_weakness.yaml}
  - {name: soleus_contracture, plant: ../pathologies/plants/soleus_contracture.yaml}
modes: [replay, adapt]
adapt: {generations: 60, popsize: 20, sigma: 0.3, seed: 1}
