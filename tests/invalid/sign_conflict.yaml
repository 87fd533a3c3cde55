# sign-conflict: an inhibitory rule whose prior only allows positive weights.
extends: base/mini.yaml
rules:
  Ia_recip:
    prior: 0.5~0.1<0,2>
