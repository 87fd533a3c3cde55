# bad-value: action must be excite or inhibit.
extends: base/mini.yaml
rules:
  Ia_mono:
    action: excites
