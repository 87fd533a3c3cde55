# The slow chain in smaller steps from its slowest walking gait: speed_modulation_paper_slow_robust's
# 0.3 m/s solution walks the unperturbed PyBullet replay at 0.451 m/s (0.38 m steps of 0.85 s),
# and the 0.3 target taken again from it in one step (speed_modulation_paper_slow_robust2) found
# only gaits that fall without the pushes: its best in 1,980 candidates came at generation 39 and
# 1,863 of its runs fell. Here the targets go down by 0.05 m/s at a time from it, 0.4, then 0.35,
# then 0.3, each from the one before, with the same scoring (every candidate with and without the
# pushes, the mean objective), 1,000 candidates each (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_paper_slow_steps.yaml --out results/speed_modulation_paper_slow_steps [--resume]
netspec: 1
kind: sweep
name: speed_modulation_paper_slow_steps
description: full control at 0.4, 0.35 and 0.3 m/s on the paper's plant, scored with and without the pushes, each from the one before, from the 0.451 m/s solution of speed_modulation_paper_slow_robust
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_paper_slow_robust/full_control/0.30/best.par
base_speed: 0.451           # its unperturbed PyBullet replay (results/speed_modulation_paper_slow_robust/table2.csv)
targets: [0.4, 0.35, 0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 50, popsize: 20, sigma: 0.3, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
