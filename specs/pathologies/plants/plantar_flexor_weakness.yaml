# A plant pathology: plantar-flexor weakness on the right, soleus and gastrocnemius at 40 % of
# their maximum isometric force (the model's 7925.0 N and 4690.6 N), everything else the paper's
# plant. A plant overlay merges onto its base key by key, as network overlays do; name it in a
# scenario's plant: (or extend a scenario and change plant:) to simulate it.
extends: ../../plants/gait9dof18musc.yaml
name: gait9dof18musc_plantar_flexor_weakness_r
muscles:
  soleus_r: {max_isometric_force: 3169.9987}
  gastroc_r: {max_isometric_force: 1876.2295}
