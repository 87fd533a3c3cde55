# Tutorial (docs/tutorial.md, "More afferents"): the afferents beyond the muscles', on the paper's
# circuit as its fork runs it. Load receptors of the foot (Ib from the ground reaction, SCONE's
# leg load) excite the extensors' motoneurons of their leg, the classic load reflex of stance;
# the vestibular trunk tilt rate excites the hip flexor when the trunk pitches backward; the knee
# angle receptor inhibits the vasti as the knee extends past a set angle (a joint receptor with
# an offset). Each weight starts small and is free for the optimizer.
extends: dirusso2023_native.yaml
name: dirusso2023_native_load_vestibular
populations:
  SN_load: {kind: sensory, receptor: leg_load, activation: relu, delay: 0.02, label: load}
  SN_vest: {kind: sensory, receptor: trunk_tilt_rate, activation: relu, label: VES}
  SN_knee: {kind: sensory, receptor: knee_angle, activation: relu, label: knee,
            offset: {name: k0, prior: "0.1~0.05<-0.5,0.5>"}}
rules:
  load_to_extensors:
    source: {role: extensor, population: SN_load}
    action: excite
    target: {role: extensor, population: MN}
    prior: 0.05~0.05<0,1>
  vestibular_to_hip_flexor:
    source: {role: agonist, population: SN_vest}
    action: excite
    target: {role: agonist, population: MN}
    when: {muscles: [iliopsoas]}
    prior: 0.05~0.05<0,1>
  knee_to_vasti:
    source: {role: agonist, population: SN_knee}
    action: inhibit
    target: {role: agonist, population: MN}
    when: {muscles: [vasti]}
    prior: -0.05~0.05<-1,0>
