# The slow end in the base's own lineage, with omega's step ten times wider: the fast end reached
# the paper's 1.91 m/s only once the CPG frequency could move (speed_modulation_fast_omega), and
# the slowest walking gait descended from results/paper_stability/best.par (speed_modulation_slow_robust
# at the 0.38 target: 0.5345 m/s, 0.37 m steps of 0.70 s, omega 3.93 rad/s) still steps at the
# base's cadence, where the paper's slow gaits take 0.84 s steps. The same scoring as slow_robust
# (every candidate with and without the pushes, the mean), targets down from it, each from the one
# before; a walking 0.3-0.45 m/s gait here would also put one lineage across the whole range for
# Table 3 (docs/speed_modulation.md).
#   netspec sweep specs/studies/speed_modulation_slow_omega.yaml --out results/speed_modulation_slow_omega [--resume]
netspec: 1
kind: sweep
name: speed_modulation_slow_omega
description: full control at 0.45, 0.38 and 0.3 m/s on the paper's plant from the base lineage's slowest walking gait, omega's step ten times wider, scored with and without the pushes
scenario: ../scenarios/dirusso2023_paper_stability.yaml
also_score: [../scenarios/dirusso2023_paper_stability_unperturbed.yaml]
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_slow_robust/full_control/0.38/best.par
base_speed: 0.5345          # its unperturbed replay (results/speed_modulation_slow_robust/table2.csv)
targets: [0.45, 0.38, 0.3]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 50, popsize: 20, sigma: 0.3, seed: 1, step_scale: {phase_oscillator.omega: 10}}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
