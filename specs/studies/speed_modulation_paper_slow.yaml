# The slow end from the paper's own slow solution. Every slow-end sweep so far started from a
# gait whose CPG frequency was near the 1.17 m/s solution's (omega 3.85-4.07 rad/s), and the
# search never moved it far; their steps stayed 0.69-0.72 s long and every candidate at 0.3 m/s
# fell. The paper's slow parameter file, spinal_slow.par (copied from its repository's
# import/initializations/, specs/params/SOURCES.md), has omega 3.01 rad/s, next to its prior's
# lower bound of 3. Its unperturbed PyBullet replay on the paper's plant walks 7.14 s at
# 0.478 m/s (0.31 m steps of 0.69 s) before it falls. Full control at 0.5, 0.4 and 0.3 m/s,
# each from the one before, 1,600 evaluations each (80 generations of 20), the main sweep's
# scenario, window, replays and search otherwise (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_paper_slow.yaml --out results/speed_modulation_paper_slow [--resume]
netspec: 1
kind: sweep
name: speed_modulation_paper_slow
description: full control at 0.5, 0.4 and 0.3 m/s on the paper's plant, each continued from the one before, from the paper's slow solution spinal_slow.par
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../params/spinal_slow.par
base_speed: 0.478           # its unperturbed PyBullet replay (falls at 7.14 s)
targets: [0.5, 0.4, 0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 80, popsize: 20, sigma: 0.3, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
