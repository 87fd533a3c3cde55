# A plant pathology: a right soleus contracture, its optimal fiber length at 80 % of the model's
# 0.044 m (a loss of serial sarcomeres: the fibers reach their passive range at shorter lengths,
# so the ankle's dorsiflexion is resisted earlier), everything else the paper's plant.
extends: ../../plants/gait9dof18musc.yaml
name: gait9dof18musc_soleus_contracture_r
muscles:
  soleus_r: {optimal_fiber_length: 0.0352}
