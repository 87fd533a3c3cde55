# Full control's slow end scored without the pushes on four runs: the table's unperturbed run and
# three draws of the 1 % sensor noise (seeds 0, 1, 2), the mean of the four objectives. Scored on
# the unperturbed run alone (speed_modulation_slow_noiseless) or with one noise draw
# (speed_modulation_slow_unperturbed), the 0.3 m/s target found gaits that walk the table's replay
# at 0.32 and 0.36 m/s but survive only 4 and 3 of 8 noise draws, and fall on the referee; the
# start, optimized with the pushes, survives all 8 at 0.36-0.45 m/s. This asks for a slow gait
# that survives the noise. From the 0.410 m/s gait (speed_modulation_slow_sigma's 0.3 target), at
# a search step of 0.1 prior standard deviations, 40 generations (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_slow_seeds.yaml --out results/speed_modulation_slow_seeds [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_seeds
description: full control at 0.3 m/s on the paper's plant from the 0.410 m/s solution, scored without the pushes on the unperturbed run and three sensor-noise draws, at a search step of 0.1 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
also_score:
  - ../scenarios/dirusso2023_paper_stability_nopush.yaml
  - ../scenarios/dirusso2023_paper_stability_nopush_seed1.yaml
  - ../scenarios/dirusso2023_paper_stability_nopush_seed2.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_slow_sigma/full_control/0.30/best.par
base_speed: 0.4102          # its unperturbed replay (results/speed_modulation_slow_sigma/table2.csv)
targets: [0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 40, popsize: 20, sigma: 0.1, seed: 3}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
