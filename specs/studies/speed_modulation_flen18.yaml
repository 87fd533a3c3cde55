# The paper's speed-modulation study (Di Russo et al. 2023, section 3.2, Tables 2 and 3), extended
# to 0.3-2.0 m/s, as first run: on the plant with Thelen's Flen at 1.8 (OpenSim 2.x's value, taken
# for OpenSim 3.3's until 2026-12-20; its scenario names specs/plants/gait9dof18musc_flen18.yaml),
# kept so that its committed results replay as made (docs/speed_modulation.md). The sweep on the
# paper's plant is specs/studies/speed_modulation.yaml.
#   netspec sweep specs/studies/speed_modulation_flen18.yaml --out results/speed_modulation_flen18 [--resume]
netspec: 1
kind: sweep
name: speed_modulation_flen18
description: full control, fixed reflexes, fixed CPGs, fixed balance and fixed CPG frequency, 0.3-2.0 m/s
scenario: ../scenarios/dirusso2023_native_stability.yaml   # pushes and 1 % sensor noise, as optimized
replay_scenario: ../scenarios/dirusso2023_native_stability_unperturbed.yaml  # the table's replay: the same plant, no pushes, no noise
backend: compiled
replay_backend: pybullet    # the co-simulation the design asks for: a compiled-plant solution must walk there too
base: ../../results/native_stability_117/best.par
base_speed: 1.17            # the paper's reference solution; this one was optimized for 1.14-1.20 m/s
targets: [0.3, 0.5, 0.7, 0.9, 1.1, 1.3, 1.5, 1.7, 1.9, 2.0]
window: 0.05                # each target's gait window: target -/+ 0.05 m/s, binding (the gait threshold set to 0)
# The conditions, as the paper's own parameter files free their rows (compare spinal.par with
# spinal_fixed_*_slow.par in its repository: the rows a condition kept are exactly spinal.par's).
conditions:
  - {name: full_control}
  - {name: fixed_reflexes, freeze: ["@reflex"], description: the 183 reflex weights and offsets}
  - name: fixed_cpgs
    description: the CPG frequency and the 45 pattern weights (the phase offsets stay free, as in spinal_fixed_cpgs_slow.par)
    freeze: [phase_oscillator.omega, "P?.ALL.PF->*"]
  - name: fixed_balance
    description: the balance PD, the initial-state offsets and the phase offsets (as spinal_fixed_balance_slow.par)
    freeze: ["@balance", "@scenario", "phase_*.offset"]
  - {name: fixed_frequency, freeze: [phase_oscillator.omega], description: the CPG frequency only}
search: {generations: 40, popsize: 20, sigma: 0.3, seed: 1}
# The paper's Table 2
reference:
  full_control: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.53, 0.84]}
  fixed_reflexes: {speed: [0.30, 1.91], step_length: [0.23, 1.08], step_duration: [0.56, 0.84]}
  fixed_cpgs: {speed: [0.44, 1.91], step_length: [0.30, 1.21], step_duration: [0.64, 0.67]}
