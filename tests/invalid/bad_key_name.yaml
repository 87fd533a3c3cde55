# bad-value: a muscle name that is not an identifier; the key is what is wrong.
extends: base/mini.yaml
muscles:
  rect-fem:
    role: both
    delay: 0.005
