# duplicate-parameter: a rule-level name template without {src}/{dst} makes every muscle's
# connection share one parameter name.
extends: base/mini.yaml
rules:
  Ia_mono:
    parameter: "Ia_mono.w"
