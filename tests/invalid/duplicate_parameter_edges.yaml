# duplicate-parameter: two added edges between different neurons share one parameter name.
extends: base/mini.yaml
patches:
  - op: add
    edges:
      - source: soleus_r.IN_Ia
        target: vasti_r.MN
        action: inhibit
        parameter: shared.w
      - source: tib_ant_r.IN_Ia
        target: vasti_r.MN
        action: inhibit
        parameter: shared.w
