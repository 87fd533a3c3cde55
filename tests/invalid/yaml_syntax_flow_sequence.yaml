# yaml-syntax: a flow sequence closed by the wrong bracket.
extends: base/mini.yaml
muscles:
  soleus:
    antagonists: [tib_ant}
