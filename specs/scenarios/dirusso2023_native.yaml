# The paper's scenario as its SCONE fork runs it (specs/examples/dirusso2023_native.yaml: SCONE's
# gait machine, the 50 ms load-onset phase reset), with SCONE's start (fibers moving with the
# initial joint speeds, the default) and the paper's objective term by term, on the paper's plant
# (Thelen's Flen 1.4, OpenSim 3.3's). spinal.par walks its 10 s here, on PyBullet, on the compiled
# plant and on OpenSim 3.3 and 4.6, at 0.93-0.97 m/s (native: 1.17; docs/fidelity.md).
netspec: 1
kind: scenario
name: dirusso2023_native
plant: ../plants/gait9dof18musc.yaml
network: ../examples/dirusso2023_native.yaml
initial_state:
  file: ../initial_states/f0918_init_walk_20170205.sto
  offsets: 0~0.01<-0.5,0.5>
  exclude: [pelvis_tx, pelvis_ty]
  load: 0.5
duration: 10
dt: 0.001
plant_substeps: 4        # the skeleton at 0.25 ms: at 0.5 ms its integration error alone makes spinal.par fall (docs/fidelity.md)
muscle_substeps: 8       # 2 trapezoidal muscle steps per skeleton step: every tendon force within 0.5 % of Fmax of OpenSim (docs/plant.md)
muscle_forces: substep   # the muscles step with the skeleton, as OpenSim integrates them (docs/plant.md)
fall_height: 0.85
# The paper's objective (import/measures/measure.scone), term by term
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
