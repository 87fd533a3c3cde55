# Fixed reflexes at the fast end, the search started afresh, as full control's fast end was
# (speed_modulation_fast_restart: CMA-ES restarted from the 1.914 m/s solution reached 1.965 m/s):
# speed_modulation_fixed_reflexes_fast's 150 generations at 2.0 m/s walk the replay at 1.754 m/s.
# This restarts CMA-ES from that best (step 0.3, omega's ten times wider, the covariance
# forgotten, another seed), the same target, 100 generations (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_reflexes_restart.yaml --out results/speed_modulation_fixed_reflexes_restart [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_reflexes_restart
description: fixed reflexes at 2.0 m/s on the paper's plant, CMA-ES restarted from speed_modulation_fixed_reflexes_fast's 1.754 m/s solution, omega's step ten times wider, 100 generations
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_fixed_reflexes_fast/fixed_reflexes/2.00/best.par
base_speed: 1.7535          # its unperturbed replay (results/speed_modulation_fixed_reflexes_fast/table2.csv)
targets: [2.0]
window: 0.05
conditions:
  - {name: fixed_reflexes, freeze: ["@reflex"], description: the 183 reflex weights and offsets}
search: {generations: 100, popsize: 20, sigma: 0.3, seed: 2, step_scale: {phase_oscillator.omega: 10}}
reference:
  fixed_reflexes: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.56, 0.84]}
