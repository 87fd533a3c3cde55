# Fixed balance at the slow end, run as the fixed-reflex slow end was: the bundled sweep's 0.5 m/s
# target (pushed run only) walks its replay at 0.889 m/s. This takes 0.7, 0.55 and 0.4 m/s from
# it, each from the one before, every candidate scored with and without the pushes (the mean
# objective) and omega's initial step ten times wider, 40 generations a target
# (speed_modulation_fixed_reflexes_slow; docs/speed_modulation.md). The frozen rows stay the
# bundled base's, since the chain froze them.
#   netspec sweep specs/studies/speed_modulation_fixed_balance_slow.yaml --out results/speed_modulation_fixed_balance_slow [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_balance_slow
description: fixed balance at 0.7, 0.55 and 0.4 m/s on the paper's plant from the bundled sweep's 0.5 m/s fixed-balance solution, scored with and without the pushes
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation/fixed_balance/0.50/best.par
base_speed: 0.8893          # its unperturbed replay (results/speed_modulation/table2.csv)
targets: [0.7, 0.55, 0.4]
window: 0.05
conditions:
  - name: fixed_balance
    description: the balance PD, the initial-state offsets and the phase offsets (as spinal_fixed_balance_slow.par)
    freeze: ["@balance", "@scenario", "phase_*.offset"]
search: {generations: 40, popsize: 20, sigma: 0.3, seed: 1, step_scale: {phase_oscillator.omega: 10}}
