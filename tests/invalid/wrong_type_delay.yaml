# wrong-type: a delay given as a list.
extends: base/mini.yaml
muscles:
  vasti:
    delay: [0.01, 0.02]
