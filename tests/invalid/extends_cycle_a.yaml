# extends-cycle: this file and extends_cycle_b.yaml extend each other.
extends: extends_cycle_b.yaml
name: cycle_a
