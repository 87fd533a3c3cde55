# Does the fast end of the speed sweep on the paper's plant stop at 1.6 m/s for want of
# evaluations? Full control at 1.9 and 2.0 m/s again, with 2.5x the main sweep's budget (100
# generations of 20 against 40), starting from the main sweep's 1.9 m/s solution (which walks
# its unperturbed replay at 1.61 m/s): specs/studies/speed_modulation.yaml's scenario, window,
# replays and search otherwise (docs/speed_modulation.md, "More evaluations at the ends").
#   netspec sweep specs/studies/speed_modulation_fast_budget.yaml --out results/speed_modulation_fast_budget [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fast_budget
description: full control at 1.9 and 2.0 m/s on the paper's plant, 2,000 evaluations each, from the main sweep's 1.9 m/s solution
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation/full_control/1.90/best.par
base_speed: 1.61            # its unperturbed replay (results/speed_modulation/table2.csv)
targets: [1.9, 2.0]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 100, popsize: 20, sigma: 0.3, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
