# The fast end with a longer budget: speed_modulation_fast_budget took the 2.0 m/s target from
# the main sweep's 1.61 to 1.72 m/s with 2,000 evaluations (about 0.1 m/s per 4,000 across its
# two targets). Full control at 2.0 m/s again from that solution, 7,000 more evaluations (350
# generations of 20), the main sweep's scenario, window, replays and search otherwise
# (docs/speed_modulation.md, "The start and the budget at the ends"). Its best came in its last
# generation, so on 2026-12-21 it was resumed to 800 generations (9,000 more evaluations, 16,000
# in all); the generations are the one search setting a --resume may change. It finished them
# on 2026-12-21 at 15:33: 1.859 m/s on the replay (1.05 m steps of 0.56 s).
#   netspec sweep specs/studies/speed_modulation_fast_long.yaml --out results/speed_modulation_fast_long [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fast_long
description: full control at 2.0 m/s on the paper's plant, 16,000 more evaluations from the fast-budget 2.0 m/s solution
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_fast_budget/full_control/2.00/best.par
base_speed: 1.722           # its unperturbed replay (results/speed_modulation_fast_budget/table2.csv)
targets: [2.0]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 800, popsize: 20, sigma: 0.3, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
