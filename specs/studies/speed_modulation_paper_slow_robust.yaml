# The slow end continued from the paper's-slow-solution sweep's 0.5 m/s gait
# (results/speed_modulation_paper_slow/full_control/0.50: optimized at 0.50 m/s with the pushes,
# 0.662 m/s on the unperturbed PyBullet replay, 0.57 m steps of 0.85 s, omega 3.00 rad/s). The
# table measures the replay without pushes, and that gait walks 0.16 m/s faster without them,
# so every candidate is also scored on the unperturbed scenario (the mean objective, as in
# speed_modulation_slow_robust). Full control at 0.45, 0.38 and 0.3 m/s, each from the one
# before, 1,200 candidates each (60 generations of 20), the main sweep's scenario, window,
# replays and search otherwise (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_paper_slow_robust.yaml --out results/speed_modulation_paper_slow_robust [--resume]
netspec: 1
kind: sweep
name: speed_modulation_paper_slow_robust
description: full control at 0.45, 0.38 and 0.3 m/s on the paper's plant, scored with and without the pushes, from the 0.5 m/s solution of the sweep from spinal_slow.par
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_paper_slow/full_control/0.50/best.par
base_speed: 0.662           # its unperturbed PyBullet replay (results/speed_modulation_paper_slow/table2.csv)
targets: [0.45, 0.38, 0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 60, popsize: 20, sigma: 0.3, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
