# yaml-key: a mapping key that is a sequence, not a plain string.
extends: base/mini.yaml
? [soleus, tib_ant]
: pair
