# Full control's slow end from the fixed-frequency chain's 0.518 m/s gait (0.35 m steps of 0.68 s
# at the base's omega, 4.01 rad/s), as speed_modulation_slow_from_frequency, but with omega's
# step three times wider than the others' (0.3 prior standard deviations at sigma 0.1) instead of
# thirty: at thirty every candidate from the second generation on fell within about 1.5 s. The
# same target, scoring and budget otherwise (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_slow_from_frequency2.yaml --out results/speed_modulation_slow_from_frequency2 [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_from_frequency2
description: full control at 0.3 m/s on the paper's plant from the 0.518 m/s fixed-frequency solution, scored with and without the pushes, sigma 0.1, omega's step three times wider
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_fixed_frequency_slow/fixed_frequency/0.35/best.par
base_speed: 0.5177          # its unperturbed replay (results/speed_modulation_fixed_frequency_slow/table2.csv)
targets: [0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 30, popsize: 20, sigma: 0.1, seed: 1, step_scale: {phase_oscillator.omega: 3}}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
