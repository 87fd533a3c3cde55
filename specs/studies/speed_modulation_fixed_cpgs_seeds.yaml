# Fixed CPGs' slow end scored as speed_modulation_slow_seeds scores full control's: without the
# pushes, on the table's unperturbed run and three draws of the 1 % sensor noise (seeds 0, 1, 2),
# the mean of the four objectives. From the slowest walking fixed-CPG gait
# (speed_modulation_fixed_cpgs_sigma's 0.55 m/s target: 0.674 m/s, 8 of 8 noise draws walked),
# 0.55 and then 0.44 m/s (the paper's fixed-CPG end), 30 generations a target
# (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_cpgs_seeds.yaml --out results/speed_modulation_fixed_cpgs_seeds [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_cpgs_seeds
description: fixed CPGs at 0.55 and 0.44 m/s on the paper's plant from the 0.674 m/s fixed-CPG solution, scored without the pushes on the unperturbed run and three sensor-noise draws, at a search step of 0.1 prior standard deviations
scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
also_score:
  - ../scenarios/dirusso2023_paper_stability_nopush.yaml
  - ../scenarios/dirusso2023_paper_stability_nopush_seed1.yaml
  - ../scenarios/dirusso2023_paper_stability_nopush_seed2.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_fixed_cpgs_sigma/fixed_cpgs/0.55/best.par
base_speed: 0.6737          # its unperturbed replay (results/speed_modulation_fixed_cpgs_sigma/table2.csv)
targets: [0.55, 0.44]
window: 0.05
conditions:
  - name: fixed_cpgs
    description: the CPG frequency and the 45 pattern weights (the phase offsets stay free, as in spinal_fixed_cpgs_slow.par)
    freeze: [phase_oscillator.omega, "P?.ALL.PF->*"]
search: {generations: 30, popsize: 20, sigma: 0.1, seed: 1}
reference:
  fixed_cpgs: {speed: [0.44, 1.91], step_length: [0.30, 1.21], step_duration: [0.64, 0.67]}
