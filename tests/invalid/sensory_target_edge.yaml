# sensory-target: an added edge that targets a sensory neuron.
extends: base/mini.yaml
patches:
  - op: add
    edges:
      - source: soleus_r.MN
        target: soleus_r.SN_Ia
        action: excite
