# unknown-muscle: a rule condition glob that matches no muscle.
extends: base/mini.yaml
rules:
  Ia_mono:
    when:
      muscles: [soleus, gastroc*]
