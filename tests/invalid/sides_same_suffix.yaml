# duplicate-name: both sides use the suffix _r, so their neurons would share names.
extends: base/mini.yaml
sides:
  names:
    left:
      suffix: _r
