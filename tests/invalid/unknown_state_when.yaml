# unknown-state: a rule gated by a gait state that is not registered.
extends: base/mini.yaml
rules:
  Ia_mono:
    when:
      states: [Stance]
