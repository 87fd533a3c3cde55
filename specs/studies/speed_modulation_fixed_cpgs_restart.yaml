# Fixed CPGs at the fast end, the search started afresh, as full control's and fixed reflexes'
# fast ends were (speed_modulation_fast_restart, speed_modulation_fixed_reflexes_restart): the
# bundled sweep's 2.0 m/s fixed-CPG solution walks the replay at 1.558 m/s, and 3,000 more
# evaluations at 1.9 m/s (speed_modulation_fixed_cpgs_fast) found nothing faster. This restarts
# CMA-ES from that 1.558 m/s solution at the 2.0 target (step 0.3, the covariance forgotten,
# seed 2), 50 generations (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_cpgs_restart.yaml --out results/speed_modulation_fixed_cpgs_restart [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_cpgs_restart
description: fixed CPGs at 2.0 m/s on the paper's plant, CMA-ES restarted from the bundled sweep's 1.558 m/s fixed-CPG solution, 50 generations
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation/fixed_cpgs/2.00/best.par
base_speed: 1.5581          # its unperturbed replay (results/speed_modulation/table2.csv)
targets: [2.0]
window: 0.05
conditions:
  - name: fixed_cpgs
    description: the CPG frequency and the 45 pattern weights (the phase offsets stay free, as in spinal_fixed_cpgs_slow.par)
    freeze: [phase_oscillator.omega, "P?.ALL.PF->*"]
search: {generations: 50, popsize: 20, sigma: 0.3, seed: 2}
reference:
  fixed_cpgs: {speed: [0.44, 1.91], step_length: [0.30, 1.21], step_duration: [0.64, 0.67]}
