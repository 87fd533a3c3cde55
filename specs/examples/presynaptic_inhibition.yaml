# Tutorial example 1 (docs/tutorial.md): a presynaptic-inhibition interneuron, written in YAML only.
# Hypothesis: the antagonist's tendon-organ afferents recruit an interneuron that inhibits the
# terminals of the agonist's Ia afferents (primary afferent depolarization), so the stretch reflex
# weakens while the antagonist is loaded.
extends: ../networks/dirusso2023.yaml
name: dirusso2023_presynaptic
populations:
  SN_Ia: {synaptic_input: true}        # Ia terminals may now receive connections
  IN_PAD: {kind: inter, activation: clip01, label: PAD}
rules:
  Ib_recruits_PAD:
    source: {role: agonist, population: SN_Ib}
    action: excite
    target: {role: agonist, population: IN_PAD}
  PAD_on_antagonist_Ia:
    source: {role: agonist, population: IN_PAD}
    action: inhibit
    target: {role: antagonist, population: SN_Ia}
    prior: -0.2~0.1<-1,0>
