# self-antagonist: a muscle that lists itself as its antagonist.
extends: base/mini.yaml
muscles:
  tib_ant:
    antagonists: [soleus, tib_ant]
