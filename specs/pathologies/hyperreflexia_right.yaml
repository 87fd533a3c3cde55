# Hyperreflexia of the right leg only (for example after a stroke): the same change as
# hyperreflexia.yaml but selected by edge name, which includes the side suffix. Parameters stay
# shared between the legs; only the right leg's connections carry the gain.
extends: ../networks/dirusso2023.yaml
name: dirusso2023_hyperreflexia_right
patches:
  - op: scale
    edges: ["*_r.SN_Ia->*_r.MN"]
    factor: 3.0
  - op: scale
    edges: ["*_r.IN_Ia->*_r.MN", "*_r.IN_Ia->*_r.IN_Ia"]
    factor: 0.25
