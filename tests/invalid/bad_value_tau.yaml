# bad-value: a negative time constant.
extends: base/mini.yaml
populations:
  IN_Ia:
    tau: -0.01
