# Full control's slow end with a smaller search step. The slowest walking gait
# (speed_modulation_paper_slow_steps' 0.4 m/s target, 0.431 m/s in 0.36 m steps of 0.85 s) is
# fragile: at the sweeps' sigma of 0.3 prior standard deviations all 20 candidates of the first
# generation around it fall (with or without the pushes), and its 0.35 and 0.3 targets came out
# faster than it. At sigma 0.1, 11 of 20 fall, at 0.03, 12 of 20 (a two-generation pilot), so
# CMA-ES has walking candidates to rank. This takes 0.35 and then 0.3 m/s from it at sigma 0.1,
# scored with and without the pushes, 50 generations a target (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_slow_sigma.yaml --out results/speed_modulation_slow_sigma [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_sigma
description: full control at 0.35 and 0.3 m/s on the paper's plant from the 0.431 m/s solution, scored with and without the pushes, at a search step of 0.1 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_paper_slow_steps/full_control/0.40/best.par
base_speed: 0.4314          # its unperturbed replay (results/speed_modulation_paper_slow_steps/table2.csv)
targets: [0.35, 0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 50, popsize: 20, sigma: 0.1, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
