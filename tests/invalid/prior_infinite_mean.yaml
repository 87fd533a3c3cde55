# bad-prior: an infinite constant is not a usable prior (omega would be inf rad/s).
extends: base/mini.yaml
cpg:
  omega: .inf
