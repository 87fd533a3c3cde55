# unknown-receptor: a receptor that is not registered.
extends: base/mini.yaml
populations:
  SN_Ib:
    receptor: golgi
