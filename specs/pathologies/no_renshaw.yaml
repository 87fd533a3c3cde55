# No Renshaw cells: the IN_RC population and every connection to or from it are removed.
extends: ../networks/dirusso2023.yaml
name: dirusso2023_no_renshaw
patches:
  - op: remove
    populations: [IN_RC]
