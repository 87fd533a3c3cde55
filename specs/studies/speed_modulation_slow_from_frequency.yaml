# Full control's slow end from the fixed-frequency chain: with omega frozen at the base's 4.01
# rad/s, speed_modulation_fixed_frequency_slow's 0.35 m/s target walks the replay at 0.518 m/s in
# 0.35 m steps of 0.68 s, as short as full control's shortest (0.36 m, in 0.86 s steps at omega
# 3.05). A slower cadence with those short steps would be a slower gait, and the chain descends
# from our base, so its solutions would put full control's slow end in the base's lineage. This
# frees every parameter again and takes 0.3 m/s from that gait, scored with and without the
# pushes, at sigma 0.1 with omega's step thirty times wider (3 prior standard deviations), 30
# generations (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_slow_from_frequency.yaml --out results/speed_modulation_slow_from_frequency [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_from_frequency
description: full control at 0.3 m/s on the paper's plant from the 0.518 m/s fixed-frequency solution, scored with and without the pushes, sigma 0.1, omega's step thirty times wider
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
search: {generations: 30, popsize: 20, sigma: 0.1, seed: 1, step_scale: {phase_oscillator.omega: 30}}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
