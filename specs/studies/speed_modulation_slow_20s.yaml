# Full control's slow end scored over 20 s in place of 10: the unperturbed run and one draw of the
# 1 % sensor noise, both without the pushes, 20 s each, the mean of the two objectives. Every
# earlier search scored 10 s, as the paper's do, and the 30 s check found many of their solutions
# to be slow transients: full control walks all 8 noise draws for 10 s down to 0.410 m/s, for 30 s
# only down to 0.480 (docs/speed_modulation.md). This asks for a slow gait that lasts. From the
# 0.410 m/s gait (speed_modulation_slow_sigma's 0.3 target), at a search step of 0.1 prior standard
# deviations; the table replays the usual 10 s unperturbed run, so that its row compares with the
# others, and scripts/speed_robustness.py --duration 30 checks it over 30 s. First run 40
# generations (its best, at generation 36, walked the replay at 0.414 m/s), then resumed to 100.
#   netspec sweep specs/studies/speed_modulation_slow_20s.yaml --out results/speed_modulation_slow_20s [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_20s
description: full control at 0.3 m/s on the paper's plant from the 0.410 m/s solution, scored over 20 s without the pushes on the unperturbed run and one sensor-noise draw, at a search step of 0.1 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability_unperturbed_20s.yaml
also_score:
  - ../scenarios/dirusso2023_paper_stability_nopush_20s.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_slow_sigma/full_control/0.30/best.par
base_speed: 0.4102          # its unperturbed replay (results/speed_modulation_slow_sigma/table2.csv)
targets: [0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 100, popsize: 20, sigma: 0.1, seed: 5}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
