# Full control below 0.3 m/s from the 0.286 m/s gait (speed_modulation_slow_025_fine's best, which
# falls at 9.76 s on the PyBullet replay), scored as it was found (the unperturbed run alone) at a
# smaller search step, 0.03 prior standard deviations: at 0.1 and 0.05 most neighbours of the slow
# gaits walk about 0.4 m/s or fall (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_slow_029_fine.yaml --out results/speed_modulation_slow_029_fine [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_029_fine
description: full control at 0.25 m/s on the paper's plant from speed_modulation_slow_025_fine's 0.286 m/s gait, scored on the unperturbed run alone, at a search step of 0.03 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_slow_025_fine/full_control/0.25/best.par
base_speed: 0.2861          # its unperturbed replay, which falls at 9.76 s (results/speed_modulation_slow_025_fine/table2.csv)
targets: [0.25]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 50, popsize: 20, sigma: 0.03, seed: 10}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
