# Full control below 0.3 m/s on the table's own criterion: speed_modulation_slow_noiseless's best
# walks the unperturbed replay at 0.323 m/s, inside its 0.3 target's window (0.25-0.35), so nothing
# there asked for slower. The issue's goal is a full-control range of 0.3-2.0 m/s; this asks for
# 0.25 (window 0.20-0.30) from that gait, scored as slow_noiseless is (the unperturbed run alone),
# at its search step of 0.1 prior standard deviations. Whatever it finds is also run under the
# noise draws and on the referee (scripts/speed_robustness.py, scripts/speed_referee.py): the
# 0.323 gait walks 4 of 8 draws (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_slow_025.yaml --out results/speed_modulation_slow_025 [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_025
description: full control at 0.25 m/s on the paper's plant from speed_modulation_slow_noiseless's 0.323 m/s solution, scored on the unperturbed run alone, at a search step of 0.1 prior standard deviations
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
search: {generations: 50, popsize: 20, sigma: 0.1, seed: 6}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
