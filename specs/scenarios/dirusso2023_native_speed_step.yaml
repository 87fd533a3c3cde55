# The native scenario (no pushes, no noise) on the circuit with a descending speed command
# (specs/examples/descending_speed.yaml), the command stepped mid-run by this scenario alone:
# MLR goes from 0 to 0.6 rad/s on both oscillators' omega at 5 s. docs/tutorial.md ("Drives")
# shows what it does to results/native_stability_117/best.par's gait:
#   netspec simulate specs/scenarios/dirusso2023_native_speed_step.yaml \
#       --params results/native_stability_117/best.par --out out/speed_step
netspec: 1
kind: scenario
extends: dirusso2023_native.yaml
plant: ../plants/gait9dof18musc_flen18.yaml   # its demo replays results/native_stability_117, optimized on this plant (Flen 1.8; the paper's is gait9dof18musc.yaml: docs/fidelity.md)
plant_substeps: 2   # and at its steps
muscle_substeps: 4
name: dirusso2023_native_speed_step
network: ../examples/descending_speed.yaml
inputs:
  MLR: {kind: step, at: 5.0, initial: 0, final: 0.6}
