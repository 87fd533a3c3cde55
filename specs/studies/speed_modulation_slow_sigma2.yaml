# Full control's slow end, one more step at the smaller search step: speed_modulation_slow_sigma
# took the slowest walking gait from 0.431 to 0.424 (0.35 target) and then 0.410 m/s (0.3
# target) at sigma 0.1. This takes the 0.3 target once more from that 0.410 m/s gait, the same
# scoring and step, 40 generations (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_slow_sigma2.yaml --out results/speed_modulation_slow_sigma2 [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_sigma2
description: full control at 0.3 m/s on the paper's plant from speed_modulation_slow_sigma's 0.410 m/s solution, scored with and without the pushes, at a search step of 0.1 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_slow_sigma/full_control/0.30/best.par
base_speed: 0.4102          # its unperturbed replay (results/speed_modulation_slow_sigma/table2.csv)
targets: [0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 40, popsize: 20, sigma: 0.1, seed: 2}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
