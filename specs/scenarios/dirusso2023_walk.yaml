# The paper's reference scenario (spinal_controller_main.scone): the paper's plant and circuit,
# its initial state with optimized offsets and a 0.5 BW initial load, 10 s at a 1 ms control step.
netspec: 1
kind: scenario
name: dirusso2023_walk
plant: ../plants/gait9dof18musc.yaml
network: ../networks/dirusso2023.yaml
initial_state:
  file: ../initial_states/f0918_init_walk_20170205.sto   # the paper's initial state (docs/sources.md)
  offsets: 0~0.01<-0.5,0.5>        # SCONE initial_state_offset
  exclude: [pelvis_tx, pelvis_ty]  # SCONE initial_state_offset_exclude = "*_tx;*_ty;lumbar*"
  load: 0.5                        # SCONE initial_load
duration: 10
dt: 0.001
plant_substeps: 2    # skeleton and contact at 0.5 ms: at 1 ms the contact chatters (docs/fidelity.md)
fall_height: 0.85
stance_threshold: 0.1
