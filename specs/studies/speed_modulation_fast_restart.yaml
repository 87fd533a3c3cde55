# Full control's fast end, the search started afresh: speed_modulation_fast_omega's 1,000
# generations at 2.0 m/s walk the replay at 1.914 m/s (its best at 600 generations walks 1.931),
# and its best objective moved last at generation 751, with CMA-ES's step still at 0.2 of the
# priors' standard deviations. This restarts CMA-ES from that best (a new mean, step 0.3 and
# omega's ten times wider, the covariance forgotten), the same target, 150 generations
# (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fast_restart.yaml --out results/speed_modulation_fast_restart [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fast_restart
description: full control at 2.0 m/s on the paper's plant, CMA-ES restarted from speed_modulation_fast_omega's 1.914 m/s solution, omega's step ten times wider, 150 generations
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_fast_omega/full_control/2.00/best.par
base_speed: 1.9142          # its unperturbed replay (results/speed_modulation_fast_omega/table2.csv)
targets: [2.0]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 150, popsize: 20, sigma: 0.3, seed: 2, step_scale: {phase_oscillator.omega: 10}}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
