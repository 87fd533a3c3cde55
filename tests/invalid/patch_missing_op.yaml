# missing-key: a patch without op.
extends: base/mini.yaml
patches:
  - rules: [Ia_mono]
    factor: 2.0
