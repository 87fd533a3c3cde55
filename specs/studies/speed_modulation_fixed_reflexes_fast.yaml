# Fixed reflexes carried on at the fast end: speed_modulation_fixed_reflexes_omega's 1.9 m/s
# target (100 generations from its 1.7 m/s solution, omega's step ten times wider) walks 1.621
# m/s in 0.56 s steps, the paper's shortest for this condition, but 0.92 m long against the
# paper's 1.08. This takes the 2.0 m/s target from it, with the same omega step, 150 generations,
# as full control's fast end kept improving over hundreds (speed_modulation_fast_omega); the
# reflex rows stay frozen at the bundled base's (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_reflexes_fast.yaml --out results/speed_modulation_fixed_reflexes_fast [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_reflexes_fast
description: fixed reflexes at 2.0 m/s on the paper's plant from speed_modulation_fixed_reflexes_omega's 1.9 m/s solution, omega's step ten times wider, 150 generations
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_fixed_reflexes_omega/fixed_reflexes/1.90/best.par
base_speed: 1.6214          # its unperturbed replay (results/speed_modulation_fixed_reflexes_omega/table2.csv)
targets: [2.0]
window: 0.05
conditions:
  - {name: fixed_reflexes, freeze: ["@reflex"], description: the 183 reflex weights and offsets}
search: {generations: 150, popsize: 20, sigma: 0.3, seed: 1, step_scale: {phase_oscillator.omega: 10}}
reference:
  fixed_reflexes: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.56, 0.84]}
