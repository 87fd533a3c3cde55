# An invalid reflexes: entry and a misspelt antagonist: both must be reported in one run, and
# the valid reflex next to the invalid one is still checked (its misspelt target).
extends: base/mini.yaml
reflexes:
  soleus_stretch:
    target: [soleus]
    length: {gain: 1}
    delay: -0.01
  drive:
    target: [solues]
    constant: 0.1
muscles:
  vasti:
    antagonists: [hamstrings, rect_fem]
