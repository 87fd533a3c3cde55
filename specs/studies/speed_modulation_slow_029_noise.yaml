# Full control below 0.3 m/s from the 0.286 m/s gait (speed_modulation_slow_025_fine's best: it walks
# the compiled plant's 10 s and OpenSim 4.6's at RungeKuttaMerson 1e-5, but falls at 9.76 s on the
# PyBullet replay). Scored on the unperturbed run and one draw of the 1 % sensor noise (no pushes),
# so that a candidate must survive a second, slightly different run, at a search step of 0.05
# prior standard deviations, 40 generations (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_slow_029_noise.yaml --out results/speed_modulation_slow_029_noise [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_029_noise
description: full control at 0.25 m/s on the paper's plant from speed_modulation_slow_025_fine's 0.286 m/s gait, scored without the pushes on the unperturbed run and one sensor-noise draw, at a search step of 0.05 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
also_score:
  - ../scenarios/dirusso2023_paper_stability_nopush.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_slow_025_fine/full_control/0.25/best.par
base_speed: 0.2861          # its unperturbed replay, which falls at 9.76 s (results/speed_modulation_slow_025_fine/table2.csv)
targets: [0.25]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 40, popsize: 20, sigma: 0.05, seed: 9}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
