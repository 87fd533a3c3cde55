# Fixed balance at the fast end, run as the fixed-reflex fast end was: the bundled sweep's 2.0 m/s
# target (40 generations, each target from the one before) walks its replay at 1.628 m/s with
# the balance PD, the initial-state offsets and the phase offsets frozen at the base's. This takes
# 1.9 and then 2.0 m/s from it with omega's initial step ten times wider and 75 generations a
# target, as speed_modulation_fixed_reflexes_omega did (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_balance_fast.yaml --out results/speed_modulation_fixed_balance_fast [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_balance_fast
description: fixed balance at 1.9 and 2.0 m/s on the paper's plant from the bundled sweep's 2.0 m/s fixed-balance solution, omega's step ten times wider, 75 generations a target
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation/fixed_balance/2.00/best.par
base_speed: 1.6277          # its unperturbed replay (results/speed_modulation/table2.csv)
targets: [1.9, 2.0]
window: 0.05
conditions:
  - name: fixed_balance
    description: the balance PD, the initial-state offsets and the phase offsets (as spinal_fixed_balance_slow.par)
    freeze: ["@balance", "@scenario", "phase_*.offset"]
search: {generations: 75, popsize: 20, sigma: 0.3, seed: 1, step_scale: {phase_oscillator.omega: 10}}
