# unknown-activation: an activation function that is not registered.
extends: base/mini.yaml
populations:
  IN_Ia:
    activation: tanh
