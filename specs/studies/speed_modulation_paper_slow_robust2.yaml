# The slow chain carried one step further: speed_modulation_paper_slow_robust's 0.3 m/s solution
# walks the unperturbed PyBullet replay at 0.451 m/s (0.38 m steps of 0.85 s; 0.421 m/s where it
# was optimized, with the pushes). The 0.3 m/s target again from it, the same search and scoring
# (every candidate with and without the pushes, the mean objective), 1,200 candidates
# (docs/speed_modulation.md). Its best walked with the pushes at 0.321 m/s but fell unperturbed
# at 6.84 s, so on 2026-12-21 (14:06) it was resumed towards 200 generations (4,000 candidates),
# and stopped at generation 99 (14:21, 1,980 candidates): no better candidate after generation 39,
# and 1,863 of its runs fell. --resume continues it.
#   netspec sweep specs/studies/speed_modulation_paper_slow_robust2.yaml --out results/speed_modulation_paper_slow_robust2 [--resume]
netspec: 1
kind: sweep
name: speed_modulation_paper_slow_robust2
description: full control at 0.3 m/s on the paper's plant, scored with and without the pushes, from the 0.3 m/s solution of speed_modulation_paper_slow_robust
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_paper_slow_robust/full_control/0.30/best.par
base_speed: 0.451           # its unperturbed PyBullet replay (results/speed_modulation_paper_slow_robust/table2.csv)
targets: [0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 200, popsize: 20, sigma: 0.3, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
