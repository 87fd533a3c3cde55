# Fixed CPGs below their slowest walking gait with the smaller search step full control's slow
# end was taken at (speed_modulation_slow_sigma): speed_modulation_fixed_cpgs_slow2's 0.5 m/s
# target walks the replay at 0.696 m/s in 0.68 s steps. This takes 0.55 m/s from that gait,
# scored with and without the pushes, at sigma 0.1, 40 generations (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_cpgs_sigma.yaml --out results/speed_modulation_fixed_cpgs_sigma [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_cpgs_sigma
description: fixed CPGs at 0.55 m/s on the paper's plant from the 0.696 m/s fixed-CPG solution, scored with and without the pushes, at a search step of 0.1 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_fixed_cpgs_slow2/fixed_cpgs/0.50/best.par
base_speed: 0.6958          # its unperturbed replay (results/speed_modulation_fixed_cpgs_slow2/table2.csv)
targets: [0.55]
window: 0.05
conditions:
  - name: fixed_cpgs
    description: the CPG frequency and the 45 pattern weights (the phase offsets stay free, as in spinal_fixed_cpgs_slow.par)
    freeze: [phase_oscillator.omega, "P?.ALL.PF->*"]
search: {generations: 40, popsize: 20, sigma: 0.1, seed: 1}
reference:
  fixed_cpgs: {speed: [0.44, 1.91], step_length: [0.30, 1.21], step_duration: [0.64, 0.67]}
