# Fixed reflexes at the fast end with omega's step ten times wider: the bundled sweep's
# fixed-reflex chain (40 generations a target, omega's step 0.03 rad/s) walks 1.46 m/s at the 1.5
# target and no faster at 1.7-2.0 (1.46-1.54 m/s), in 0.62-0.66 s steps, where the paper's reach
# 1.91 m/s. With the reflexes fixed the CPG frequency is the condition's main lever on cadence, and
# in full control widening its step took the 2.0 m/s target from 1.72 to 1.93 m/s
# (speed_modulation_fast_omega). The reflex rows stay frozen at the base's, which are the bundled
# base's (results/paper_stability/best.par) since the chain froze them (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_reflexes_omega.yaml --out results/speed_modulation_fixed_reflexes_omega [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_reflexes_omega
description: fixed reflexes at 1.7 and 1.9 m/s on the paper's plant from the bundled sweep's 1.5 m/s fixed-reflex solution, omega's step ten times wider
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation/fixed_reflexes/1.50/best.par
base_speed: 1.4599          # its unperturbed replay (results/speed_modulation/table2.csv)
targets: [1.7, 1.9]
window: 0.05
conditions:
  - {name: fixed_reflexes, freeze: ["@reflex"], description: the 183 reflex weights and offsets}
search: {generations: 100, popsize: 20, sigma: 0.3, seed: 1, step_scale: {phase_oscillator.omega: 10}}
reference:
  fixed_reflexes: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.56, 0.84]}
