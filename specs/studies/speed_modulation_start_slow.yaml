# Does the start hold the slow end back? The paper's repository has its initial state at seven
# forward speeds (import/initializations/f0918_init_walk_20170205_050txu.sto ... _200txu.sto: the
# same state but pelvis_tx_u at 0.5-2.0 m/s); the main sweep starts every target at the file's
# 1.25 m/s. Full control at 0.5 and 0.3 m/s again, exactly as the main sweep ran them (the same
# scenario, window, search of 800 evaluations, replays, and continuation: 0.5 from the 0.7 m/s
# solution, 0.3 from 0.5), but each started at its target speed (start_speed: target).
# docs/speed_modulation.md, "The start and the budget at the ends".
#   netspec sweep specs/studies/speed_modulation_start_slow.yaml --out results/speed_modulation_start_slow [--resume]
netspec: 1
kind: sweep
name: speed_modulation_start_slow
description: full control at 0.5 and 0.3 m/s on the paper's plant, each started at its target speed, from the main sweep's 0.7 m/s solution
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation/full_control/0.70/best.par
base_speed: 0.925           # its unperturbed replay (results/speed_modulation/table2.csv)
start_speed: target
targets: [0.5, 0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 40, popsize: 20, sigma: 0.3, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
