# Fixed reflexes' slow end scored as speed_modulation_slow_seeds scores full control's: without the
# pushes, on the table's unperturbed run and three draws of the 1 % sensor noise (seeds 0, 1, 2),
# the mean of the four objectives. From the slowest walking fixed-reflex gait
# (speed_modulation_fixed_reflexes_sigma's 0.4 m/s target: 0.522 m/s, 6 of 8 noise draws walked),
# 0.4 and then 0.3 m/s (the paper's fixed-reflex end), omega's step as in that sweep (x30 at sigma
# 0.1), 30 generations a target (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_reflexes_seeds.yaml --out results/speed_modulation_fixed_reflexes_seeds [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_reflexes_seeds
description: fixed reflexes at 0.4 and 0.3 m/s on the paper's plant from the 0.522 m/s fixed-reflex solution, scored without the pushes on the unperturbed run and three sensor-noise draws, at a search step of 0.1 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
also_score:
  - ../scenarios/dirusso2023_paper_stability_nopush.yaml
  - ../scenarios/dirusso2023_paper_stability_nopush_seed1.yaml
  - ../scenarios/dirusso2023_paper_stability_nopush_seed2.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_fixed_reflexes_sigma/fixed_reflexes/0.40/best.par
base_speed: 0.5217          # its unperturbed replay (results/speed_modulation_fixed_reflexes_sigma/table2.csv)
targets: [0.4, 0.3]
window: 0.05
conditions:
  - {name: fixed_reflexes, freeze: ["@reflex"], description: the 183 reflex weights and offsets}
search: {generations: 30, popsize: 20, sigma: 0.1, seed: 1, step_scale: {phase_oscillator.omega: 30}}
reference:
  fixed_reflexes: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.56, 0.84]}
