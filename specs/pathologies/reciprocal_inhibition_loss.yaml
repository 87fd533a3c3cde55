# Loss of reciprocal Ia inhibition: the Ia interneurons no longer inhibit the antagonists.
extends: ../networks/dirusso2023.yaml
name: dirusso2023_no_reciprocal_Ia
patches:
  - op: remove
    rules: [Ia_reciprocal_IN, Ia_reciprocal_MN]
