# The paper's comparison scenario for the Ong 2019 reflex controller (ong_main.scone): the same
# plant, initial state (16 optimized offsets, 0.5 BW initial load) and 10 s as the paper's own
# scenario, with the ong2019 network. Its best parameters: specs/params/ong_best.par.
netspec: 1
kind: scenario
name: ong2019_walk
plant: ../plants/gait9dof18musc.yaml
network: ../networks/ong2019.yaml
initial_state:
  file: ../initial_states/f0918_init_walk_20170205.sto   # state_init_file of ong_main.scone
  offsets: 0~0.01<-0.5,0.5>        # SCONE initial_state_offset
  exclude: [pelvis_tx, pelvis_ty]  # SCONE initial_state_offset_exclude = "*_tx;*_ty;lumbar*"
  load: 0.5                        # SCONE initial_load
duration: 10                       # max_duration
dt: 0.001
plant_substeps: 2    # skeleton and contact at 0.5 ms, as the paper's scenario (docs/fidelity.md)
fall_height: 0.85
