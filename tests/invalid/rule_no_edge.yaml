# rule-no-edge (a warning): an extensor->extensor rule when no muscle is an extensor.
extends: base/mini.yaml
muscles:
  soleus: {role: flexor}
  vasti: {role: flexor}
  hamstrings: {role: flexor}
rules:
  Ib_ext:
    description: no muscle is an extensor any more
