# unknown-key: a typo'd key nested in a muscle.
extends: base/mini.yaml
muscles:
  tib_ant:
    dealy: 0.03
