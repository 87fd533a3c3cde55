# Tutorial (docs/tutorial.md, "Populations at other granularities"): a two-level CPG of flexor and
# extensor half-centres per leg with commissural interneurons, the structure of the Rybak and
# Danner models, driving the paper's muscles in place of its phase oscillators. Per leg: a
# rhythm-generator half-centre for flexion (RG_F) and one for extension (RG_E) that inhibit each
# other, each with a slow adaptation neuron (A_F, A_E, tau 0.6 s) that inhibits it (a Matsuoka
# oscillator: mutual inhibition plus adaptation, on a tonic drive); a commissural interneuron
# (CIN, the V0 pathway) carries each leg's flexor centre to the other leg's, for left-right
# alternation; pattern-formation neurons (PF_F, PF_E) relay the rhythm to the flexor and extensor
# motoneurons. The weights are fixed (constants) at values that oscillate; the reflexes and the
# balance PD of the paper's circuit stay.
extends: dirusso2023_native.yaml
name: half_centre_cpg
cpg: null                      # the paper's phase oscillators and patterns are taken out
drives:
  brainstem: {schedule: {kind: constant, value: 1.0}, label: MLR}
  kick: {schedule: {kind: step, at: 0.1, initial: 1.0, final: 0.0}, label: start}  # the first 0.1 s
populations:
  RG_F: {kind: inter, activation: relu, scope: leg, tau: 0.05, label: RG-F}
  RG_E: {kind: inter, activation: relu, scope: leg, tau: 0.05, label: RG-E}
  A_F: {kind: inter, activation: relu, scope: leg, tau: 0.6, label: adapt-F}
  A_E: {kind: inter, activation: relu, scope: leg, tau: 0.6, label: adapt-E}
  CIN: {kind: inter, activation: relu, scope: leg, tau: 0.02, label: V0}
  PF_F: {kind: inter, activation: clip01, scope: leg, label: PF-F}
  PF_E: {kind: inter, activation: clip01, scope: leg, label: PF-E}
rules:
  # the rhythm generator of each leg: drive, mutual inhibition, adaptation
  drive_F: {source: {drive: brainstem}, action: excite, target: {role: agonist, population: RG_F}, prior: 1}
  drive_E: {source: {drive: brainstem}, action: excite, target: {role: agonist, population: RG_E}, prior: 1.1}
  F_inhibits_E: {source: {role: agonist, population: RG_F}, action: inhibit, target: {role: agonist, population: RG_E}, prior: -2}
  E_inhibits_F: {source: {role: agonist, population: RG_E}, action: inhibit, target: {role: agonist, population: RG_F}, prior: -2}
  F_adapts: {source: {role: agonist, population: RG_F}, action: excite, target: {role: agonist, population: A_F}, prior: 1}
  E_adapts: {source: {role: agonist, population: RG_E}, action: excite, target: {role: agonist, population: A_E}, prior: 1}
  F_fatigue: {source: {role: agonist, population: A_F}, action: inhibit, target: {role: agonist, population: RG_F}, prior: -2.5}
  E_fatigue: {source: {role: agonist, population: A_E}, action: inhibit, target: {role: agonist, population: RG_E}, prior: -2.5}
  # left-right alternation: each leg's flexor centre inhibits the other's through a commissural interneuron
  F_to_CIN: {source: {role: agonist, population: RG_F}, action: excite, target: {role: agonist, population: CIN}, prior: 1}
  CIN_crosses: {source: {role: agonist, population: CIN}, action: inhibit,
                target: {role: agonist, population: RG_F, side: contralateral}, prior: -1.5}
  # pattern formation: the half-centres' activity to the flexor and extensor motoneurons
  RG_F_to_PF: {source: {role: agonist, population: RG_F}, action: excite, target: {role: agonist, population: PF_F}, prior: 1}
  RG_E_to_PF: {source: {role: agonist, population: RG_E}, action: excite, target: {role: agonist, population: PF_E}, prior: 1}
  PF_F_to_flexors: {source: {role: flexor, population: PF_F}, action: excite, target: {role: flexor, population: MN},
                    prior: "0.3~0.1<0,1>"}
  PF_E_to_extensors: {source: {role: extensor, population: PF_E}, action: excite, target: {role: extensor, population: MN},
                      prior: "0.3~0.1<0,1>"}
patches:
  # the start: the right flexor centre alone is kicked for 0.1 s, so that the legs start apart
  - op: add
    edges: [{source: kick.DRV, target: leg_r.RG_F, action: excite, prior: 1}]
