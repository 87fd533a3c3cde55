# Fixed reflexes below their slowest walking gait with a smaller search step, as full control's
# slow end was taken at sigma 0.1 (speed_modulation_slow_sigma): speed_modulation_fixed_reflexes_slow's
# 0.45 m/s target walks the replay at 0.536 m/s in 0.84 s steps and its 0.3 m/s target fell. This
# takes 0.4 m/s from that gait, scored with and without the pushes, at sigma 0.1 with omega's
# step thirty times wider (so omega's own step, 3 prior standard deviations, is the earlier
# runs'), 50 generations
# (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_reflexes_sigma.yaml --out results/speed_modulation_fixed_reflexes_sigma [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_reflexes_sigma
description: fixed reflexes at 0.4 m/s on the paper's plant from the 0.536 m/s fixed-reflex solution, scored with and without the pushes, at a search step of 0.1 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_fixed_reflexes_slow/fixed_reflexes/0.45/best.par
base_speed: 0.5358          # its unperturbed replay (results/speed_modulation_fixed_reflexes_slow/table2.csv)
targets: [0.4]
window: 0.05
conditions:
  - {name: fixed_reflexes, freeze: ["@reflex"], description: the 183 reflex weights and offsets}
search: {generations: 50, popsize: 20, sigma: 0.1, seed: 1, step_scale: {phase_oscillator.omega: 30}}
reference:
  fixed_reflexes: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.56, 0.84]}
