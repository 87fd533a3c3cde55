# The paper's scenario with SCONE's five-state gait machine for its circuit
# (specs/examples/dirusso2023_scone_gait.yaml); otherwise as dirusso2023_walk.yaml, without the
# objective's measures. docs/fidelity.md compares the two replays of spinal.par.
netspec: 1
kind: scenario
name: dirusso2023_walk_scone_gait
plant: ../plants/gait9dof18musc.yaml
network: ../examples/dirusso2023_scone_gait.yaml
initial_state:
  file: ../initial_states/f0918_init_walk_20170205.sto
  offsets: 0~0.01<-0.5,0.5>
  exclude: [pelvis_tx, pelvis_ty]
  load: 0.5
duration: 10
dt: 0.001
plant_substeps: 2
fall_height: 0.85
