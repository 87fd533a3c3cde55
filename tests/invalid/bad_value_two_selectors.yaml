# bad-value: a patch selects with both rules and edges.
extends: base/mini.yaml
patches:
  - op: scale
    rules: [Ia_mono]
    edges: ["*_r.SN_Ia->*_r.MN"]
    factor: 2.0
