# bad-template: naming.weight uses a field that does not exist.
extends: base/mini.yaml
naming:
  weight: "{src}.{bogus}->{dst}.w"
