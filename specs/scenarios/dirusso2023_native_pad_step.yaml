# The native scenario on the circuit with descending presynaptic inhibition of the triceps surae's
# Ia afferents (specs/examples/descending_presynaptic.yaml), switched on by this scenario at 5 s
# (PAD 0 -> 1). docs/tutorial.md ("Drives") shows what it does:
#   netspec simulate specs/scenarios/dirusso2023_native_pad_step.yaml \
#       --params results/native_stability_117/best.par --out out/pad_step
netspec: 1
kind: scenario
extends: dirusso2023_native.yaml
plant: ../plants/gait9dof18musc_flen18.yaml   # its demo replays results/native_stability_117, optimized on this plant (Flen 1.8; the paper's is gait9dof18musc.yaml: docs/fidelity.md)
plant_substeps: 2   # and at its steps
muscle_substeps: 4
name: dirusso2023_native_pad_step
network: ../examples/descending_presynaptic.yaml
inputs:
  PAD: {kind: step, at: 5.0, initial: 0, final: 1.0}
