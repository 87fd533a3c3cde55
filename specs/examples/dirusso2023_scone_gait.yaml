# The paper's circuit with SCONE's five-state gait machine instead of the two-state default: what
# its ong_2019_pelvis_tilt include runs (GaitStateController, stance_load_threshold = 0.1, the other
# thresholds at SCONE's defaults, none optimized). See docs/fidelity.md for the replay.
extends: ../networks/dirusso2023.yaml
name: dirusso2023_scone_gait
gait: {machine: scone}
