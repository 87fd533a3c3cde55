# The paper's comparison scenario for the Ong 2019 reflex controller (ong_main.scone): the same
# plant, initial state (16 optimized offsets, 0.5 BW initial load) and 10 s as the paper's own
# scenario, with the ong2019 network. Its best parameters: specs/params/ong_best.par.
netspec: 1
kind: scenario
name: ong2019_walk
plant: ../plants/gait9dof18musc_flen18.yaml   # the plant results/ were optimized on (Flen 1.8; the paper's is gait9dof18musc.yaml, Flen 1.4: docs/fidelity.md)
network: ../networks/ong2019.yaml
initial_state:
  file: ../initial_states/f0918_init_walk_20170205.sto   # state_init_file of ong_main.scone
  offsets: 0~0.01<-0.5,0.5>        # SCONE initial_state_offset
  exclude: [pelvis_tx, pelvis_ty]  # SCONE initial_state_offset_exclude = "*_tx;*_ty;lumbar*"
  load: 0.5                        # SCONE initial_load
  fibers: rest   # as the committed results in results/ were optimized; SCONE's start is "moving" (docs/fidelity.md)
duration: 10                       # max_duration
dt: 0.001
plant_substeps: 2    # skeleton and contact at 0.5 ms, as the paper's scenario (docs/fidelity.md)
# the plant the committed results in results/ were optimized on: the pinned knee and one first-order
# muscle step (the paper's plant is the exact knee and 4 trapezoidal steps, the default; docs/fidelity.md)
custom_joints: pinned
muscle_scheme: euler
muscle_substeps: 1
fall_height: 0.85
# ong_main.scone's objective: the same import/measures/measure.scone as the paper's scenario
measures:
  - {kind: gait, name: Gait, weight: 100, threshold: 0.05, min_velocity: 1.09,
     max_velocity: 1.01}   # as the paper wrote it, max below min: in effect 1.04-1.09 m/s (docs/measures.md)
  - kind: effort
    name: Effort
    weight: 1
    measure_type: uchida2016
    use_cost_of_transport: true
    specific_tension: 0.60e6
    slow_twitch_ratios: {hamstrings*: 0.499, bifemsh*: 0.529, glut_max*: 0.55, iliopsoas*: 0.5, rect_fem*: 0.387,
                         vasti*: 0.484, gastroc*: 0.546, soleus*: 0.759, tib_ant*: 0.721}
  - {kind: effort, name: SquaredActivation, weight: 0.5, measure_type: squared_activation, use_cost_of_transport: true}
  - {kind: dof_limit, name: AnkleLimits, weight: 0.1, dofs: [ankle_angle_l, ankle_angle_r], squared_force_penalty: 1}
  - {kind: dof_limit, name: KneeLimits, weight: 0.1, dofs: [knee_angle_l, knee_angle_r], squared_force_penalty: 1}
  - {kind: dof_limit, name: HipLimits, weight: 0.1, dofs: [hip_flexion_l, hip_flexion_r], squared_force_penalty: 1}
  - {kind: body, name: HeadStabilityY, weight: 0.25, body: head, direction: [0, 1, 0],
     acceleration: {min: -4.903325, max: 4.903325, squared_penalty: 1}}
  - {kind: body, name: HeadStabilityX, weight: 0.25, body: head, direction: [1, 0, 0],
     acceleration: {min: -2.4516625, max: 2.4516625, squared_penalty: 1}}
