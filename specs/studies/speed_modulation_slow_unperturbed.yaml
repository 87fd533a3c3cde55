# Full control's slow end scored without the pushes. Around the slowest walking gait
# (speed_modulation_slow_sigma's 0.3 m/s target: 0.410 m/s in 0.36 m steps of 0.86 s), the
# candidates at sigma 0.1 that walk slower than about 0.35 m/s fall on the unperturbed run, at
# 3-7 s, after slowing down step by step; the scoring with the pushes keeps the search at the
# gaits that survive them, 0.41 m/s. The table's criterion is the unperturbed replay, so this
# scores every candidate there (compiled plant, no pushes, no noise) and once more with the 1 %
# sensor noise (still no pushes), the mean of the two, so that a gait tuned to one noiseless run
# alone does not pass (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_slow_unperturbed.yaml --out results/speed_modulation_slow_unperturbed [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_unperturbed
description: full control at 0.3 m/s on the paper's plant from the 0.410 m/s solution, scored without the pushes (with and without the sensor noise), at a search step of 0.1 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
also_score: [../scenarios/dirusso2023_paper_stability_nopush.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_slow_sigma/full_control/0.30/best.par
base_speed: 0.4102          # its unperturbed replay (results/speed_modulation_slow_sigma/table2.csv)
targets: [0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 50, popsize: 20, sigma: 0.1, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
