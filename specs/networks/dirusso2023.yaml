# The spinal network of Di Russo et al. 2023 (J. Neural Eng. 20 066006): Table 1, the 16 reflex
# rules of its SCONE SegmentalController, two coupled CPGs with five raised-cosine patterns, and
# the stance-gated pelvis-tilt PD of Ong et al. 2019. Numbers from the paper's scenario files
# (see docs/sources.md); parameter names follow SCONE so that spinal.par maps one-to-one.
netspec: 1
name: dirusso2023
description: >-
  Two coupled CPGs, a reflex network of leaky-integrator sensory neurons, Ia/II/Ib/Ib+
  interneurons, Renshaw cells and motoneurons, and a stance-gated trunk balance PD.
references:
  - Di Russo A et al. 2023 J. Neural Eng. 20 066006, doi:10.1088/1741-2552/acfdcc

defaults:
  tau: 0.01                     # s, every neuron
  segment: L5                   # SCONE put every muscle in one segment
  excite: 0.5~0.1<0,2>          # SCONE excitatory_synapse
  inhibit: -0.5~0.1<-2,0>       # SCONE inhibitory_synapse

sides:
  names:
    right: {suffix: _r}
    left: {suffix: _l}
  share_parameters: true        # the paper optimizes one set for both legs

populations:
  SN_Ia: {kind: sensory, receptor: spindle_velocity, activation: relu, label: Ia}
  SN_II:
    kind: sensory
    receptor: spindle_length
    activation: relu
    label: II
    offset: {name: w0, prior: "-0.8~0.1<-1.5,0>"}   # SCONE length_offset
  SN_Ib: {kind: sensory, receptor: tendon_force, activation: relu, label: Ib}
  IN_Ia: {kind: inter, activation: clip01, label: Ia-IN}
  IN_II: {kind: inter, activation: clip01, label: II-IN}
  IN_Ib: {kind: inter, activation: clip01, label: Ib-IN}
  IN_Ib+: {kind: inter, activation: clip01, label: Ib+IN}
  IN_RC: {kind: inter, activation: clip01, label: RC}
  MN: {kind: motor, activation: clip01, label: MN}
  PF: {kind: pattern, activation: identity, label: PF}

# Table 1. Delays: delay/neural_delay_testing.txt of the paper's repository.
muscles:
  gastroc:    {label: GAS,   role: both,     antagonists: [tib_ant],             delay: 0.020}
  soleus:     {label: SOL,   role: extensor, antagonists: [tib_ant],             delay: 0.020}
  tib_ant:    {label: TA,    role: flexor,   antagonists: [gastroc, soleus],     delay: 0.020}
  iliopsoas:  {label: ILPSO, role: flexor,   antagonists: [glut_max, hamstrings], delay: 0.005}
  glut_max:   {label: GMAX,  role: extensor, antagonists: [iliopsoas],           delay: 0.005}
  hamstrings: {label: HAMS,  role: both,     antagonists: [rect_fem, vasti],     delay: 0.005}
  vasti:      {label: VAS,   role: extensor, antagonists: [hamstrings, bifemsh], delay: 0.010}
  bifemsh:    {label: BFSH,  role: flexor,   antagonists: [rect_fem, vasti],     delay: 0.010}
  rect_fem:   {label: RF,    role: both,     antagonists: [hamstrings, bifemsh], delay: 0.005}

rules:
  # monosynaptic Ia excitation and disynaptic reciprocal Ia inhibition (figure 4a)
  Ia_monosynaptic:     {source: {role: agonist, population: SN_Ia}, action: excite,  target: {role: agonist, population: MN}}
  Ia_to_interneuron:   {source: {role: agonist, population: SN_Ia}, action: excite,  target: {role: agonist, population: IN_Ia}}
  Ia_reciprocal_IN:    {source: {role: agonist, population: IN_Ia}, action: inhibit, target: {role: antagonist, population: IN_Ia}}
  Ia_reciprocal_MN:    {source: {role: agonist, population: IN_Ia}, action: inhibit, target: {role: antagonist, population: MN}}
  # group II facilitation and reciprocal inhibition (figure 4b)
  II_to_interneuron:   {source: {role: agonist, population: SN_II}, action: excite,  target: {role: agonist, population: IN_II}}
  II_excitation:       {source: {role: agonist, population: IN_II}, action: excite,  target: {role: agonist, population: MN}}
  II_reciprocal_MN:    {source: {role: agonist, population: IN_II}, action: inhibit, target: {role: antagonist, population: MN}}
  # Ib autogenic inhibition (figure 4c)
  Ib_to_interneuron:   {source: {role: agonist, population: SN_Ib}, action: excite,  target: {role: agonist, population: IN_Ib}}
  Ib_autogenic:        {source: {role: agonist, population: IN_Ib}, action: inhibit, target: {role: agonist, population: MN}}
  Ib_reciprocal_IN:    {source: {role: agonist, population: IN_Ib}, action: inhibit, target: {role: antagonist, population: IN_Ib}}
  # disynaptic Ib facilitation of extensors (figure 4d)
  Ib_extensor_to_IN:   {source: {role: extensor, population: SN_Ib}, action: excite, target: {role: extensor, population: IN_Ib+}}
  Ib_extensor_MN:      {source: {role: extensor, population: IN_Ib+}, action: excite, target: {role: extensor, population: MN}}
  # Renshaw cells (figure 4e)
  RC_recurrent:        {source: {role: agonist, population: MN},    action: excite,  target: {role: agonist, population: IN_RC}}
  RC_to_MN:            {source: {role: agonist, population: IN_RC}, action: inhibit, target: {role: agonist, population: MN}}
  RC_reciprocal_RC:    {source: {role: agonist, population: IN_RC}, action: inhibit, target: {role: antagonist, population: IN_RC}}
  RC_reciprocal_Ia:    {source: {role: agonist, population: IN_RC}, action: inhibit, target: {role: antagonist, population: IN_Ia}}

cpg:
  oscillator: phase
  population: PF
  omega: 4.5~0.1<3,7>           # rad/s, SCONE PhaseOscillator
  coupling: 1.0                 # rad/s; gamma is not stated in the paper (docs/sources.md)
  reset: heel_strike
  initial_phase: {left: 3.14, right: 0.0}   # SCONE initial_phase = [3.14 0]
  phase_offset: 0~0.01<-0.5,0.5>            # SCONE initial_state_offset, applied to the phases
  patterns:
    P0: {mean: 0.1, half_width: 0.2}
    P1: {mean: 0.3, half_width: 0.2}
    P2: {mean: 0.5, half_width: 0.2}
    P3: {mean: 0.7, half_width: 0.2}
    P4: {mean: 0.9, half_width: 0.2}
  weights: {population: MN, muscles: ["*"], prior: "0.1~0.1<-1,1>"}

# Ong et al. 2019 pelvis-tilt PD (ong_controller/ong_2019_pelvis_tilt.scone), stance only.
# Priors inside {...} are quoted: a comma ends a value in a YAML flow mapping.
balance:
  signal: pelvis_tilt
  delay: 0.005
  gate: [EarlyStance, LateStance]
  population: MN
  muscles:
    hamstrings: {P0: "0~0.1<-0.5,0.5>", KP: "0.8~0.1<-10,10>",  KV: "0.5~0.1<-10,10>"}
    glut_max:   {P0: "0~0.1<-0.5,0.5>", KP: "0.2~0.1<-10,10>",  KV: "0.7~0.1<-10,10>"}
    iliopsoas:  {P0: "0~0.1<-0.5,0.5>", KP: "-1.0~0.1<-10,10>", KV: "-1.0~0.1<-10,10>"}
