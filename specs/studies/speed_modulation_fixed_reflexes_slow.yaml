# Fixed reflexes at the slow end, from its chain's 0.7 m/s solution,
# scored with and without the pushes: the bundled sweep's chains (40 generations a target, the
# pushed run only) walk no slower than 0.83 m/s with the reflexes fixed and 0.89 m/s with the
# CPGs fixed (their 0.5 m/s targets replay at 0.86 and 0.91 m/s, their 0.3 m/s targets fall),
# where the paper's reach 0.30 and 0.44 m/s. Full control went below 0.6 m/s only with smaller
# target steps and the unperturbed run scored too (speed_modulation_slow_robust, paper_slow_steps);
# this gives the fixed-reflex condition the same, with omega's step ten times wider (fixed CPGs:
# speed_modulation_fixed_cpgs_slow). The frozen rows stay the bundled base's, since the chain
# froze them (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_reflexes_slow.yaml --out results/speed_modulation_fixed_reflexes_slow [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_reflexes_slow
description: fixed reflexes at 0.6, 0.45 and 0.3 m/s on the paper's plant from its chain's 0.7 m/s solution, scored with and without the pushes
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation/fixed_reflexes/0.70/best.par
base_speed: 0.8275          # its unperturbed replay (results/speed_modulation/table2.csv)
targets: [0.6, 0.45, 0.3]
window: 0.05
conditions:
  - {name: fixed_reflexes, freeze: ["@reflex"], description: the 183 reflex weights and offsets}
search: {generations: 40, popsize: 20, sigma: 0.3, seed: 1, step_scale: {phase_oscillator.omega: 10}}
reference:
  fixed_reflexes: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.56, 0.84]}
