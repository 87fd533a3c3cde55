# The paper's no-CPG ablation (spinal_controller_no_cpgs.scone sets every pattern weight to 0):
# the pattern neurons lose their connections and their 45 weights. The oscillators, omega and
# the phase offsets stay, as in SCONE (spinal_no_cpgs_imitate.par has 211 = 256 - 45 rows).
extends: ../networks/dirusso2023.yaml
name: dirusso2023_no_cpg
patches:
  - op: remove
    parameters: ["P*.ALL.PF->*.ALL.MN.w"]
