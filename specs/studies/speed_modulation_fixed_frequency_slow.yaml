# Fixed CPG frequency at the slow end: the bundled sweep's 0.5 m/s target (pushed run only) walks
# its replay at 0.685 m/s with omega frozen at the base's. This takes 0.55, 0.45 and 0.35 m/s
# from it, each from the one before, every candidate scored with and without the pushes (the
# mean objective), 40 generations a target, as the other conditions' slow ends were run
# (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_frequency_slow.yaml --out results/speed_modulation_fixed_frequency_slow [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_frequency_slow
description: fixed CPG frequency at 0.55, 0.45 and 0.35 m/s on the paper's plant from the bundled sweep's 0.5 m/s fixed-frequency solution, scored with and without the pushes
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation/fixed_frequency/0.50/best.par
base_speed: 0.6847          # its unperturbed replay (results/speed_modulation/table2.csv)
targets: [0.55, 0.45, 0.35]
window: 0.05
conditions:
  - {name: fixed_frequency, freeze: [phase_oscillator.omega], description: the CPG frequency only}
search: {generations: 40, popsize: 20, sigma: 0.3, seed: 1}
