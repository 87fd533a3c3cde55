# receptor-mismatch: a sensory population without receptor.
extends: base/mini.yaml
populations:
  SN_II:
    kind: sensory
