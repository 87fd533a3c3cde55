# The paper's stability stage (dirusso2023_native_stability.yaml: its eq. 14, the pelvis pushes at
# 3 and 4 s, 1 % sensor noise, the text's 1.10-1.25 m/s window) on the paper's plant as it stands
# since 2026-12-20: Thelen's Flen 1.4 (OpenSim 3.3's), the skeleton at 0.25 ms with 8 muscle steps
# per control step and the muscles stepped with it, as dirusso2023_native.yaml. The committed
# native_stability runs were made on the Flen 1.8 plant; this is where spinal.par is re-optimized
# on the paper's (results/paper_stability, docs/fidelity.md).
netspec: 1
kind: scenario
extends: dirusso2023_native_stability.yaml
name: dirusso2023_paper_stability
plant: ../plants/gait9dof18musc.yaml
plant_substeps: 4
muscle_substeps: 8
muscle_forces: substep
