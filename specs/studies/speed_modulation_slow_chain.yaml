# The slow end continued from the first slow gait found with the pushes: the 0.5 m/s target of
# speed_modulation_slow_start.yaml walks its unperturbed replay at 0.686 m/s. Full control at 0.5
# m/s again from it (800 more evaluations) and at 0.3 m/s from that, the main sweep's scenario,
# window, search and replays otherwise (docs/speed_modulation.md, "The start and the budget at
# the ends").
#   netspec sweep specs/studies/speed_modulation_slow_chain.yaml --out results/speed_modulation_slow_chain [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_chain
description: full control at 0.5 then 0.3 m/s on the paper's plant, continued from the slow-start 0.5 m/s solution
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_slow_start/full_control/0.50/best.par
base_speed: 0.686           # its unperturbed replay (results/speed_modulation_slow_start/table2.csv)
targets: [0.5, 0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 40, popsize: 20, sigma: 0.3, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
