# extends-missing: the base file does not exist.
extends: base/no_such_base.yaml
name: orphan
