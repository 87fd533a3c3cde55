# unknown-node: an added edge names a neuron that does not exist.
extends: base/mini.yaml
patches:
  - op: add
    edges:
      - source: soleus_r.SN_Ia
        target: gastroc_r.MN
        action: excite
