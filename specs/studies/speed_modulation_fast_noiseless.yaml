# Full control past 2.0 m/s on the table's own criterion: the unperturbed run alone (no pushes, no
# noise), as speed_modulation_slow_noiseless and slow_025 score the slow end. Scored with the pushes
# (speed_modulation_fast_21), 3,000 evaluations at 2.1 m/s left the replay at 1.966 m/s: under the
# pushes the same gaits walk about 1.88 m/s, and the search's candidates fell in half the runs.
# From fast_21's best, at a search step of 0.1 prior standard deviations, omega's ten times wider
# (docs/speed_modulation.md). Whatever it finds is also run under the noise draws and on the referee.
# First run 50 generations (its best, at generation 21, walked the replay at 2.033 m/s), then
# resumed to 120.
#   netspec sweep specs/studies/speed_modulation_fast_noiseless.yaml --out results/speed_modulation_fast_noiseless [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fast_noiseless
description: full control at 2.1 m/s on the paper's plant from speed_modulation_fast_21's 1.966 m/s solution, scored on the unperturbed run alone, at a search step of 0.1 prior standard deviations, omega's ten times wider
scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_fast_21/full_control/2.10/best.par
base_speed: 1.9661          # its unperturbed replay (results/speed_modulation_fast_21/table2.csv)
targets: [2.1]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 120, popsize: 20, sigma: 0.1, seed: 7, step_scale: {phase_oscillator.omega: 10}}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
