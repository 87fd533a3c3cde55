# rule-no-edge (a warning, not an error): an extensor->extensor rule when no muscle is an
# extensor. The spec still loads and expands.
extends: base/mini.yaml
muscles:
  soleus: {role: flexor}
  vasti: {role: flexor}
  hamstrings: {role: flexor}
rules:
  Ib_ext: null
  Ib_ext_IN:
    source: {role: extensor, population: SN_Ib}
    action: excite
    target: {role: extensor, population: IN_Ia}
