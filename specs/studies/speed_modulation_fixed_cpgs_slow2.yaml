# Fixed CPGs at the slow end, carried on: speed_modulation_fixed_cpgs_slow's 0.6 m/s target walks
# its replay at 0.732 m/s (0.49 m steps of 0.67 s; the bundled chain's slowest was 0.89), and its
# 0.45 target, taken from that in one step, falls at 8.82 s of its replay (0.467 m/s until then). This takes the
# 0.6 target again from the 0.732 m/s gait, then 0.5 from that, with the same scoring (with and
# without the pushes) and budget (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_fixed_cpgs_slow2.yaml --out results/speed_modulation_fixed_cpgs_slow2 [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fixed_cpgs_slow2
description: fixed CPGs at 0.6 and 0.5 m/s on the paper's plant from speed_modulation_fixed_cpgs_slow's 0.732 m/s gait, scored with and without the pushes
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_fixed_cpgs_slow/fixed_cpgs/0.60/best.par
base_speed: 0.7316          # its unperturbed replay (results/speed_modulation_fixed_cpgs_slow/table2.csv)
targets: [0.6, 0.5]
window: 0.05
conditions:
  - name: fixed_cpgs
    description: the CPG frequency and the 45 pattern weights (the phase offsets stay free, as in spinal_fixed_cpgs_slow.par)
    freeze: [phase_oscillator.omega, "P?.ALL.PF->*"]
search: {generations: 50, popsize: 20, sigma: 0.3, seed: 1}
reference:
  fixed_cpgs: {speed: [0.44, 1.91], step_length: [0.30, 1.21], step_duration: [0.64, 0.67]}
