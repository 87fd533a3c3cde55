# The paper's test of Dzeladini et al. 2014: CPG input to the hip muscles only. As in the paper's
# spinal_hip_cpgs_imitate.par, the pattern weights of the other muscles are fixed at 0 (constant
# priors are not optimized), so that file's 256 names still match.
extends: ../networks/dirusso2023.yaml
name: dirusso2023_hip_cpg_only
patches:
  - op: set
    parameters:
      - "P*.ALL.PF->bifemsh.ALL.MN.w"
      - "P*.ALL.PF->vasti.ALL.MN.w"
      - "P*.ALL.PF->gastroc.ALL.MN.w"
      - "P*.ALL.PF->soleus.ALL.MN.w"
      - "P*.ALL.PF->tib_ant.ALL.MN.w"
    prior: 0
    note: iliopsoas, glut_max, hamstrings and rect_fem keep their CPG weights
