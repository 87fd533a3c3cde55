# The 0.268 m/s gait (speed_modulation_slow_pybullet3's best) walks the PyBullet replay but only 5 of 8
# sensor-noise draws. Scored on PyBullet on the unperturbed run and one noise draw (no pushes), so that a
# candidate must survive a second, slightly different run of the replay's plant; sigma 0.02, the CPG
# frequency 5x, 40 generations (twice the cost of slow_pybullet3's).
#   netspec sweep specs/studies/speed_modulation_slow_pybullet_noise.yaml --out results/speed_modulation_slow_pybullet_noise [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_pybullet_noise
description: full control at 0.25 m/s on the paper's plant from speed_modulation_slow_pybullet3's 0.268 m/s gait, every candidate scored on PyBullet unperturbed and under one sensor-noise draw (no pushes), at a search step of 0.02 prior standard deviations (the CPG frequency 0.1)
scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
also_score:
  - ../scenarios/dirusso2023_paper_stability_nopush.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: pybullet
replay_backend: pybullet
base: ../../results/speed_modulation_slow_pybullet3/full_control/0.25/best.par
base_speed: 0.2677          # its unperturbed replay on PyBullet, which walks (results/speed_modulation_slow_pybullet3/table2.csv)
targets: [0.25]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 40, popsize: 20, sigma: 0.02, seed: 13, step_scale: {phase_oscillator.omega: 5}}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
