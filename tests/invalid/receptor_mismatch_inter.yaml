# receptor-mismatch: an interneuron population with a receptor.
extends: base/mini.yaml
populations:
  IN_Ia:
    receptor: spindle_length
