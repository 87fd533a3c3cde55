# The paper's second stage (its eq. 13, measure_mimic_unstable.scone): after imitation, make the
# spinal controller walk while it mimics the reference gait's muscle activations. The reference is
# a replay of the Ong 2019 controller in our plant, regenerated from parameters (never committed):
#   netspec simulate specs/scenarios/ong2019_walk.yaml --params results/ong_reopt/best.par --out out/ong_reference
# Weights as the paper's text: mimic 10, gait 100 (1.10-1.25 m/s), effort 1, limits 0.1, head 0.25.
netspec: 1
kind: scenario
name: dirusso2023_mimic
plant: ../plants/gait9dof18musc_flen18.yaml   # the plant results/ were optimized on (Flen 1.8; the paper's is gait9dof18musc.yaml, Flen 1.4: docs/fidelity.md)
network: ../networks/dirusso2023.yaml
initial_state:
  file: ../initial_states/f0918_init_walk_20170205.sto   # the paper's initial state (docs/sources.md)
  offsets: 0~0.01<-0.5,0.5>        # SCONE initial_state_offset
  exclude: [pelvis_tx, pelvis_ty]  # SCONE initial_state_offset_exclude = "*_tx;*_ty;lumbar*"
  load: 0.5                        # SCONE initial_load
duration: 10
dt: 0.001
plant_substeps: 2    # skeleton and contact at 0.5 ms: at 1 ms the contact chatters (docs/fidelity.md)
# the plant the committed results in results/ were optimized on: the pinned knee and one first-order
# muscle step (the paper's plant is the exact knee and 4 trapezoidal steps, the default; docs/fidelity.md)
custom_joints: pinned
muscle_scheme: euler
muscle_substeps: 1
fall_height: 0.85
stance_threshold: 0.1
# measure_mimic_unstable.scone's terms, with the gait term of the paper's text in place of its StepMeasure
measures:
  # the reference is the committed Ong re-optimization's gait, replayed into out/ the first time it is needed
  - {kind: mimic, name: Mimic, weight: 10, file: ../../out/ong_reference/trajectories.npz, include: ["*.activation"],
     generate: {scenario: ong2019_walk.yaml, params: ../../results/ong_reopt/best.par}}
  - {kind: gait, name: Gait, weight: 100, threshold: 0.05, min_velocity: 1.10, max_velocity: 1.25}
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
