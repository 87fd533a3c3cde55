# speed_modulation_slow_steps.yaml with every candidate also scored without the pushes and the
# noise: the first solution at the 0.3 m/s target (speed_modulation_slow_chain) walks 10 s with
# the pushes on both plants but falls at 8.1 s without them, on both. The same base, targets,
# budget and replays; the objective is the mean of the scenario's and the unperturbed scenario's
# (also_score, docs/optimize.md). An A/B against speed_modulation_slow_steps: does scoring the
# unperturbed run too give slow gaits that walk their replay?
#   netspec sweep specs/studies/speed_modulation_slow_robust.yaml --out results/speed_modulation_slow_robust [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_robust
description: speed_modulation_slow_steps with each candidate scored on the pushes and noise and without them (the mean)
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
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
