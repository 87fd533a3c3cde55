# The slow end of the speed sweep on the paper's plant (full control, 0.9 down to 0.3 m/s),
# optimized without the pelvis pushes (docs/speed_modulation.md, "The slow end without the pushes,
# on the paper's plant"): specs/studies/speed_modulation.yaml's base, window, search, continuation
# and replays, optimized on dirusso2023_paper_stability_nopush.yaml. The first pilot of this, on
# the Flen 1.8 plant, is specs/studies/speed_modulation_nopush.yaml.
#   netspec sweep specs/studies/speed_modulation_nopush_paper.yaml --out results/speed_modulation_nopush_paper [--resume]
netspec: 1
kind: sweep
name: speed_modulation_nopush_paper
description: full control at 0.3-0.9 m/s on the paper's plant, optimized with sensor noise but without the pelvis pushes
scenario: ../scenarios/dirusso2023_paper_stability_nopush.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/paper_stability/best.par
base_speed: 1.17
targets: [0.3, 0.5, 0.7, 0.9]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 40, popsize: 20, sigma: 0.3, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
