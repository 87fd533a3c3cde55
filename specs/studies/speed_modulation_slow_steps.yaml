# The slow end in smaller steps: speed_modulation_slow_chain went from its 0.5 m/s solution
# (0.613 m/s on the unperturbed replay) straight to 0.3 m/s and found a gait that survives the
# pushes on the compiled plant at 0.367 m/s but falls at 8.11 s on the PyBullet replay. Here
# the continuation from that 0.5 m/s solution walks down in steps of 0.07-0.08 m/s (0.45, 0.38,
# 0.3), 1,200 evaluations each (60 generations of 20), the main sweep's scenario, window,
# replays and search otherwise (docs/speed_modulation.md, "The start and the budget at the ends").
#   netspec sweep specs/studies/speed_modulation_slow_steps.yaml --out results/speed_modulation_slow_steps [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_steps
description: full control at 0.45, 0.38 and 0.3 m/s on the paper's plant, each continued from the one before, from the slow-chain 0.5 m/s solution
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_slow_chain/full_control/0.50/best.par
base_speed: 0.613           # its unperturbed replay (results/speed_modulation_slow_chain/table2.csv)
targets: [0.45, 0.38, 0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 60, popsize: 20, sigma: 0.3, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
