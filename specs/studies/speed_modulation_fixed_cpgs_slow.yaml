# Fixed CPGs at the slow end, from its chain's 0.7 m/s solution, scored with and without the
# pushes: the bundled sweep's fixed-CPG chain (40 generations a target, the pushed run only) walks
# no slower than 0.89 m/s (its 0.5 m/s target replays at 0.91, its 0.3 target falls), where the
# paper's reaches 0.44 m/s in 0.30 m steps at its base's cadence (0.64-0.67 s). With the CPG
# frequency and pattern weights frozen, a slower gait must take shorter steps at the same cadence.
# The same smaller target steps and scoring as speed_modulation_fixed_reflexes_slow; the frozen
# rows stay the bundled base's, since the chain froze them (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_cpgs_slow.yaml --out results/speed_modulation_fixed_cpgs_slow [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_cpgs_slow
description: fixed CPGs at 0.6 and 0.45 m/s on the paper's plant from its chain's 0.7 m/s solution, scored with and without the pushes
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation/fixed_cpgs/0.70/best.par
base_speed: 0.8946          # its unperturbed replay (results/speed_modulation/table2.csv)
targets: [0.6, 0.45]
window: 0.05
conditions:
  - name: fixed_cpgs
    description: the CPG frequency and the 45 pattern weights (the phase offsets stay free, as in spinal_fixed_cpgs_slow.par)
    freeze: [phase_oscillator.omega, "P?.ALL.PF->*"]
search: {generations: 50, popsize: 20, sigma: 0.3, seed: 1}
reference:
  fixed_cpgs: {speed: [0.44, 1.91], step_length: [0.30, 1.21], step_duration: [0.64, 0.67]}
