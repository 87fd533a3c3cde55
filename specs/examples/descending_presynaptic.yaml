# Tutorial (docs/tutorial.md, "Drives"): presynaptic inhibition of Ia afferents from a descending
# drive. Hypothesis: a supraspinal command depolarizes the terminals of the triceps surae's Ia
# afferents (primary afferent depolarization), so their monosynaptic and Ia-interneuron actions
# weaken without the muscles' spindles changing. The drive, PAD, subtracts from the soleus and
# gastrocnemius Ia neurons' input (weight -1, fixed: one unit of drive removes one unit of the
# afferent's signal). It is 0 here, so the circuit behaves as the native one; a scenario turns it
# on by name (specs/scenarios/dirusso2023_native_pad_step.yaml).
extends: dirusso2023_native.yaml
name: dirusso2023_native_descending_pad
populations:
  SN_Ia: {synaptic_input: true}        # the Ia terminals may now receive connections
drives:
  PAD: {schedule: {kind: constant, value: 0}, label: PAD, description: descending presynaptic inhibition of triceps Ia}
rules:
  PAD_on_triceps_Ia:
    source: {drive: PAD}
    action: inhibit
    target: {role: agonist, population: SN_Ia}
    when: {muscles: [soleus, gastroc]}
    prior: -1
