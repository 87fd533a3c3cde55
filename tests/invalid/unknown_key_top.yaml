# unknown-key: a typo'd top-level key.
extends: base/mini.yaml
descripton: the typo is in the key
