# dirusso2023_stability.yaml with SCONE's five-state gait machine for the paper's circuit, the
# faithful choice (docs/fidelity.md, item 3); everything else identical.
# The paper's stability stage (its eq. 14 with the perturbations of section 2.3): the reference
# scenario plus 100 N on the pelvis, backward at 3 s and forward at 4 s for 0.2 s each, 1 %
# proportional noise on every sensory signal, and the paper's speed window of 1.10-1.25 m/s.
netspec: 1
kind: scenario
name: dirusso2023_stability_scone_gait
plant: ../plants/gait9dof18musc_flen18.yaml   # the plant results/ were optimized on (Flen 1.8; the paper's is gait9dof18musc.yaml, Flen 1.4: docs/fidelity.md)
network: ../examples/dirusso2023_scone_gait.yaml   # SCONE's five-state gait machine (docs/fidelity.md)
initial_state:
  file: ../initial_states/f0918_init_walk_20170205.sto   # the paper's initial state (docs/sources.md)
  offsets: 0~0.01<-0.5,0.5>        # SCONE initial_state_offset
  exclude: [pelvis_tx, pelvis_ty]  # SCONE initial_state_offset_exclude = "*_tx;*_ty;lumbar*"
  load: 0.5                        # SCONE initial_load
  fibers: rest   # as the committed results in results/ were optimized; SCONE's start is "moving" (docs/fidelity.md)
duration: 10
dt: 0.001
plant_substeps: 2    # skeleton and contact at 0.5 ms: at 1 ms the contact chatters (docs/fidelity.md)
# the plant the committed results in results/ were optimized on: the pinned knee and one first-order
# muscle step (the paper's plant is the exact knee and 4 trapezoidal steps, the default; docs/fidelity.md)
custom_joints: pinned
muscle_scheme: euler
muscle_substeps: 1
fall_height: 0.85
sensor_noise: 0.01      # the paper's noise_p (SCONE's NoiseController proportional_noise = 0.01)
seed: 0
perturbations:
  - {body: pelvis, start: 3.0, duration: 0.2, force: [-100, 0, 0]}
  - {body: pelvis, start: 4.0, duration: 0.2, force: [100, 0, 0]}
stance_threshold: 0.1
# The paper's objective (import/measures/measure.scone), term by term, with the speed window of its text
measures:
  - {kind: gait, name: Gait, weight: 100, threshold: 0.05, min_velocity: 1.10, max_velocity: 1.25}  # the paper's text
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
