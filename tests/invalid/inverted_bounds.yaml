# inverted-bounds: lower bound above the upper one.
extends: base/mini.yaml
rules:
  Ia_mono:
    prior: 0.5~0.1<2,0>
