# An A/B of the CPG frequency's step at the fast end: speed_modulation_fast_long took the 2.0 m/s
# target from the fast-budget solution (1.722 m/s) with sigma 0.3 for every parameter, which
# gives omega an initial step of 0.03 rad/s; over its first 3,000 evaluations its best objective
# went 20.85 to 18.96 and omega went down, not up (4.46 to 4.30 by 7,000), while the cadence is
# what its gait lacks (0.61 s steps against the paper's 0.53 s at 1.91 m/s). The same start, the
# same target, search and seed, with omega's step ten times wider (search.step_scale), 3,000
# evaluations (150 generations of 20) (docs/speed_modulation.md). It replayed at 1.775 m/s in
# 0.54 s steps, objective 16.29 against fast_long's 18.96 at the same budget, so on 2026-12-21 it
# was resumed towards 400 generations (8,000 evaluations; the generations are the one search
# setting a --resume may change), stopped at 322 and resumed again on 2026-12-21 (14:06)
# towards 600 (12,000 evaluations), where it replayed at 1.931 m/s (0.525 s steps); resumed
# again (15:14) towards 700, then (15:25, two workers) towards 800: objective 10.72, 1.914 m/s.
# Resumed (15:38) towards 1,000, finished at 15:55: no better best after 800 (still 10.72, 1.914 m/s).
#   netspec sweep specs/studies/speed_modulation_fast_omega.yaml --out results/speed_modulation_fast_omega [--resume]
netspec: 1
kind: sweep
name: speed_modulation_fast_omega
description: full control at 2.0 m/s on the paper's plant from the fast-budget 2.0 m/s solution, with omega's initial step ten times wider
scenario: ../scenarios/dirusso2023_paper_stability.yaml
replay_scenario: ../scenarios/dirusso2023_paper_stability_unperturbed.yaml
backend: compiled
replay_backend: pybullet
base: ../../results/speed_modulation_fast_budget/full_control/2.00/best.par
base_speed: 1.722           # its unperturbed replay (results/speed_modulation_fast_budget/table2.csv)
targets: [2.0]
window: 0.05
conditions:
  - {name: full_control}
search: {generations: 1000, popsize: 20, sigma: 0.3, seed: 1, step_scale: {phase_oscillator.omega: 10}}
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
