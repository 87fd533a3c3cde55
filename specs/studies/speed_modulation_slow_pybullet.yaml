# Full control below 0.3 m/s, searched on the replay's own plant. The 0.286 m/s gait
# (speed_modulation_slow_025_fine's best) walks the compiled plant's 10 s and OpenSim 4.6's at
# RungeKuttaMerson 1e-5 but falls at 9.76 s on PyBullet, which is Table 2's replay; searches scored
# on the compiled plant kept finding such gaits. This one scores every candidate on PyBullet
# (about 7x slower an evaluation), unperturbed, at a search step of 0.05 prior standard deviations.
#   netspec sweep specs/studies/speed_modulation_slow_pybullet.yaml --out results/speed_modulation_slow_pybullet [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_pybullet
description: full control at 0.25 m/s on the paper's plant from speed_modulation_slow_025_fine's 0.286 m/s gait, every candidate scored on PyBullet (the replay's backend), unperturbed, at a search step of 0.05 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: pybullet
replay_backend: pybullet
base: ../../results/speed_modulation_slow_025_fine/full_control/0.25/best.par
base_speed: 0.2861          # its unperturbed replay, which falls at 9.76 s (results/speed_modulation_slow_025_fine/table2.csv)
targets: [0.25]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 40, popsize: 20, sigma: 0.05, seed: 10}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
