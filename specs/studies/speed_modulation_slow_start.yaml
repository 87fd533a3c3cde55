# Can the slow end of the speed sweep on the paper's plant be reached with the pushes when the
# search starts from a slow gait? The main sweep's slow targets, continued from 0.9 m/s, came out
# walking 0.83-0.97 m/s; the no-push pilot's 0.5 m/s solution walks 0.45 m/s but not robustly
# (falls at 8.4-9.9 s on its replays). Full control at 0.5 and 0.3 m/s from that solution, with the
# pushes and noise of the main sweep and 2.5x its budget (100 generations of 20): the main
# sweep's scenario, window and replays otherwise (docs/speed_modulation.md, "More evaluations at
# the ends").
#   netspec sweep specs/studies/speed_modulation_slow_start.yaml --out results/speed_modulation_slow_start [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_start
description: full control at 0.5 and 0.3 m/s on the paper's plant with the pushes, 2,000 evaluations each, from the no-push pilot's 0.5 m/s solution
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_nopush_paper/full_control/0.50/best.par
base_speed: 0.45            # its 10 s on the compiled plant without pushes (it falls at 8.4-9.9 s on PyBullet)
targets: [0.5, 0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 100, popsize: 20, sigma: 0.3, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
