# wrong-type: extends must be a file path.
extends: [base/mini.yaml]
name: listed
