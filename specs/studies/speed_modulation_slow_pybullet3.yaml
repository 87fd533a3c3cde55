# speed_modulation_slow_pybullet2 found nothing better than its 0.312 m/s start in 800 candidates at
# 0.05 prior standard deviations (its neighbours walk at 0.41-0.45 m/s or fall). Nearer candidates
# (0.02), the CPG frequency, which sets the cadence, at five times that step; scored on PyBullet.
#   netspec sweep specs/studies/speed_modulation_slow_pybullet3.yaml --out results/speed_modulation_slow_pybullet3 [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_pybullet3
description: full control at 0.25 m/s on the paper's plant from speed_modulation_slow_pybullet's 0.312 m/s gait, every candidate scored on PyBullet (the replay's backend), unperturbed, at a search step of 0.02 prior standard deviations (the CPG frequency 0.1)
scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: pybullet
replay_backend: pybullet
base: ../../results/speed_modulation_slow_pybullet/full_control/0.25/best.par
base_speed: 0.3116          # its unperturbed replay on PyBullet, which walks (results/speed_modulation_slow_pybullet/table2.csv)
targets: [0.25]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 40, popsize: 20, sigma: 0.02, seed: 12, step_scale: {phase_oscillator.omega: 5}}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
