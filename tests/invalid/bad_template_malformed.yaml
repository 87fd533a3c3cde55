# bad-template: a rule-level parameter template with an unclosed brace.
extends: base/mini.yaml
rules:
  Ia_mono:
    parameter: "{src}.{dst"
