# Tutorial (docs/tutorial.md, "Drives"): a descending speed command. The paper's circuit as its
# SCONE fork runs it (dirusso2023_native.yaml) with one drive, MLR (the mesencephalic locomotor
# region's command, as CPG models take it), added to both oscillators' frequency: omega + MLR
# (rad/s, the gain fixed at 1). The drive is 0 here, so the circuit is the native one; a scenario
# changes it by name (specs/scenarios/dirusso2023_native_speed_step.yaml) without touching this file.
extends: dirusso2023_native.yaml
name: dirusso2023_native_speed_command
drives:
  MLR: {schedule: {kind: constant, value: 0}, label: MLR, description: descending speed command (rad/s on omega)}
cpg:
  frequency_drive: {drive: MLR, gain: 1}
