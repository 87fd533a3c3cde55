# extends-cycle: this file and extends_cycle_a.yaml extend each other.
extends: extends_cycle_a.yaml
name: cycle_b
