# A pilot of the speed sweep's slow end (0.9, 0.7 and 0.5 m/s), full control only, optimized without the pelvis pushes
# (docs/speed_modulation.md, "The pushes switch the slow solutions' gait"): with the pushes the
# slow targets' solutions reach their speed only after the backward push at 3 s. Everything else
# is the first sweep's (specs/studies/speed_modulation_flen18.yaml, the Flen 1.8 plant): base, window, search, replays.
#   netspec sweep specs/studies/speed_modulation_nopush.yaml --out results/speed_modulation_nopush [--resume]
netspec: 1
kind: sweep
name: speed_modulation_nopush
description: full control at 0.5, 0.7 and 0.9 m/s, optimized with sensor noise but without the pelvis pushes
scenario: ../scenarios/dirusso2023_native_stability_nopush.yaml
replay_scenario: ../scenarios/dirusso2023_native_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/native_stability_117/best.par
base_speed: 1.17
targets: [0.5, 0.7, 0.9]     # the pilot: the main sweep's continuation to 0.5 (0.3 continues from it: add it and --resume)
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 40, popsize: 20, sigma: 0.3, seed: 1}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
