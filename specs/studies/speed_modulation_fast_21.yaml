# Full control past 2.0 m/s: speed_modulation_fast_restart's best walks the replay at 1.965 m/s,
# inside its 2.0 target's window (1.95-2.05), so nothing there asked for more. The issue's goal is a
# full-control range of 0.3-2.0 m/s; this asks for 2.1 (window 2.05-2.15) from that solution, with
# fast_restart's search (step 0.3, omega's ten times wider), 150 generations
# (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fast_21.yaml --out results/speed_modulation_fast_21 [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fast_21
description: full control at 2.1 m/s on the paper's plant from speed_modulation_fast_restart's 1.965 m/s solution, omega's step ten times wider, 150 generations
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_fast_restart/full_control/2.00/best.par
base_speed: 1.9651          # its unperturbed replay (results/speed_modulation_fast_restart/table2.csv)
targets: [2.1]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 150, popsize: 20, sigma: 0.3, seed: 4, step_scale: {phase_oscillator.omega: 10}}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
