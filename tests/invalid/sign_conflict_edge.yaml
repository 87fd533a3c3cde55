# sign-conflict: an added inhibitory edge whose prior only allows positive weights.
extends: base/mini.yaml
patches:
  - op: add
    edges:
      - source: soleus_r.IN_Ia
        target: vasti_r.MN
        action: inhibit
        prior: 0.5~0.1<0,2>
