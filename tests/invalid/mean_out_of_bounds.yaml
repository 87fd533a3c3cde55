# mean-out-of-bounds: the mean lies above the upper bound.
extends: base/mini.yaml
cpg:
  omega: 9~0.1<3,7>
