# Full control's slow end scored on the table's own criterion alone: the unperturbed run
# (compiled plant, no pushes, no noise), from the slowest walking gait (speed_modulation_slow_sigma's
# 0.3 m/s target: 0.410 m/s). speed_modulation_slow_unperturbed is the same search with every
# candidate scored once more with the sensor noise; this one, without that, tells how much a gait
# fitted to one noiseless run gains, and the referee (scripts/speed_referee.py) whether it holds
# on OpenSim (docs/speed_modulation.md). Seed 2, so that the two searches draw other candidates.
#   netspec sweep specs/studies/speed_modulation_slow_noiseless.yaml --out results/speed_modulation_slow_noiseless [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_noiseless
description: full control at 0.3 m/s on the paper's plant from the 0.410 m/s solution, scored on the unperturbed run alone (no pushes, no noise), at a search step of 0.1 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_slow_sigma/full_control/0.30/best.par
base_speed: 0.4102          # its unperturbed replay (results/speed_modulation_slow_sigma/table2.csv)
targets: [0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 50, popsize: 20, sigma: 0.1, seed: 2}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
