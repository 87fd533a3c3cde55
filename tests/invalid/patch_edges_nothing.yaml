# patch-selects-nothing: an edges glob that matches no connection.
extends: base/mini.yaml
patches:
  - op: remove
    edges: ["*_r.SN_Ia->*_r.MN", "*_r.SN_II->*_r.MN"]
