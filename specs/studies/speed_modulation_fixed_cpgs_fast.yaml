# Fixed CPGs at the fast end with a longer search: the bundled sweep's fixed-CPG chain (40
# generations a target) walks no faster than 1.56 m/s (its 2.0 m/s target, 1.00 m steps of 0.64
# s), where the paper's reaches 1.91 m/s in 1.21 m steps at its base's cadence (0.64-0.67 s).
# With the CPG frequency frozen a faster gait must take longer steps; full control went from 1.72
# to 1.93 m/s at the 2.0 target only over hundreds of generations (speed_modulation_fast_long,
# speed_modulation_fast_omega). This gives the fixed-CPG 2.0 m/s solution 150 generations at the
# 1.9 target; the frozen rows stay the bundled base's, since the chain froze them
# (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_cpgs_fast.yaml --out results/speed_modulation_fixed_cpgs_fast [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_cpgs_fast
description: fixed CPGs at 1.9 m/s on the paper's plant from the bundled sweep's 2.0 m/s fixed-CPG solution, 150 generations
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation/fixed_cpgs/2.00/best.par
base_speed: 1.5581          # its unperturbed replay (results/speed_modulation/table2.csv)
targets: [1.9]
window: 0.05
conditions:
  - name: fixed_cpgs
    description: the CPG frequency and the 45 pattern weights (the phase offsets stay free, as in spinal_fixed_cpgs_slow.par)
    freeze: [phase_oscillator.omega, "P?.ALL.PF->*"]
search: {generations: 150, popsize: 20, sigma: 0.3, seed: 1}
reference:
  fixed_cpgs: {speed: [0.44, 1.91], step_length: [0.30, 1.21], step_duration: [0.64, 0.67]}
