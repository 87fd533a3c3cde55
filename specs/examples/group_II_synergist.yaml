# Tutorial example 2 (docs/tutorial.md): an excitatory group II pathway to a synergist.
# The paper's spec leaves synergists out; here gastrocnemius and soleus become synergists and each
# one's group II interneuron excites the other's motoneuron.
extends: ../networks/dirusso2023.yaml
name: dirusso2023_II_synergist
muscles:
  gastroc: {synergists: [soleus]}
  soleus: {synergists: [gastroc]}
rules:
  II_synergist:
    source: {role: agonist, population: IN_II}
    action: excite
    target: {role: synergist, population: MN}
