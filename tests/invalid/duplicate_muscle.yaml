# duplicate-name: the muscle soleus is defined twice in one mapping.
extends: base/mini.yaml
muscles:
  soleus:
    role: extensor
    delay: 0.02
  soleus:
    role: flexor
    delay: 0.02
