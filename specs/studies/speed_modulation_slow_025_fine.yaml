# speed_modulation_slow_025 at half its search step (0.05 prior standard deviations): at 0.1, 1,000
# candidates around the 0.323 m/s gait found nothing better; its neighbours at that step walk about
# 0.40 m/s or fall, so CMA-ES's mean moved away from it. Nearer candidates may keep its slowness
# (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_slow_025_fine.yaml --out results/speed_modulation_slow_025_fine [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_025_fine
description: full control at 0.25 m/s on the paper's plant from speed_modulation_slow_noiseless's 0.323 m/s solution, scored on the unperturbed run alone, at a search step of 0.05 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_slow_noiseless/full_control/0.30/best.par
base_speed: 0.3230          # its unperturbed replay (results/speed_modulation_slow_noiseless/table2.csv)
targets: [0.25]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 50, popsize: 20, sigma: 0.05, seed: 8}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
