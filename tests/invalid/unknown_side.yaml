# unknown-side: an initial phase for a side that is not defined.
extends: base/mini.yaml
cpg:
  initial_phase:
    middle: 1.57
