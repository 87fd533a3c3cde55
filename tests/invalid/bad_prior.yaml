# bad-prior: two tildes.
extends: base/mini.yaml
rules:
  Ia_mono:
    prior: 0.5~~0.1
