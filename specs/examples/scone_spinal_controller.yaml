# Tutorial (docs/tutorial.md, section 10): the structure of SCONE's own SpinalController
# (scone-core's src/sconelib/scone/controllers/SpinalController.cpp at 6a315db7, read as
# docs/scone_semantics.md section 7 says) written in this language for the paper's 9 muscles per
# leg: per-muscle length (L) and force (F) inputs, the vestibular trunk signals (VES) and the leg
# load (LD) per side, Ia (IA) and Ib (IB) interneurons per muscle group with their antagonist
# groups, Renshaw cells (RC) per muscle, and the flexor and extensor CPG neurons the controller had
# until 2022 (per side, fed by the flexors' and extensors' length inputs, inhibiting each other).
# Links SCONE normalises by their number of sources say normalize: true. What differs (section 7):
# SCONE's weights take their sign from their prior, here from the action except for the biases
# (action: signed: the weight's own sign, either way, as SCONE's); its two-way delays
# are here one-way afferent delays (the paper's Table 1); its per-neuron biases are one constant
# drive with a weight per neuron (only the motoneurons' here). Its neurons have no time constant:
# tau far below the 1 ms step gives its one-synapse-per-step update.
netspec: 1
name: scone_spinal_controller
description: SCONE's SpinalController (L, F, VES, LD inputs; IA, IB per muscle group; RC; flexor/extensor CPG neurons)
references:
  - Geijtenbeek T, SCONE (scone-core), SpinalController
defaults:
  tau: 0.00001                  # s: y = u each step (a = exp(-dt/tau) = 0)
  segment: L5
  excite: 0.2~0.1<0,2>
  inhibit: -0.2~0.1<-2,0>
sides:
  names: {right: {suffix: _r}, left: {suffix: _l}}
  share_parameters: true        # SCONE: one parameter per link, both sides
populations:
  L: {kind: sensory, receptor: spindle_length, activation: relu, label: L}
  F: {kind: sensory, receptor: tendon_force, activation: relu, label: F}
  VES: {kind: sensory, receptor: trunk_tilt, activation: identity, scope: leg, label: VES-p}
  VESv: {kind: sensory, receptor: trunk_tilt_rate, activation: identity, scope: leg, label: VES-v}
  LD: {kind: sensory, receptor: leg_load, activation: clip01, scope: leg, delay: 0.01, label: LD}
  IA: {kind: inter, activation: relu, scope: group, label: IA}
  IB: {kind: inter, activation: relu, scope: group, label: IB}
  RC: {kind: inter, activation: relu, label: RC}
  CPG_F: {kind: inter, activation: relu, scope: leg, label: CPG-F}
  CPG_E: {kind: inter, activation: relu, scope: leg, label: CPG-E}
  MN: {kind: motor, activation: clip01, label: MN}
muscles:
  hamstrings: {label: HAMS,  role: both,     delay: 0.005}
  bifemsh:    {label: BFSH,  role: flexor,   delay: 0.010}
  glut_max:   {label: GMAX,  role: extensor, delay: 0.005}
  iliopsoas:  {label: ILPSO, role: flexor,   delay: 0.005}
  rect_fem:   {label: RF,    role: both,     delay: 0.005}
  vasti:      {label: VAS,   role: extensor, delay: 0.010}
  gastroc:    {label: GAS,   role: both,     delay: 0.020}
  soleus:     {label: SOL,   role: extensor, delay: 0.020}
  tib_ant:    {label: TA,    role: flexor,   delay: 0.020}
groups:
  hip_flexors:     {muscles: [iliopsoas, rect_fem], antagonists: [hip_extensors]}
  hip_extensors:   {muscles: [glut_max, hamstrings], antagonists: [hip_flexors]}
  knee_flexors:    {muscles: [hamstrings, bifemsh, gastroc], antagonists: [knee_extensors]}
  knee_extensors:  {muscles: [vasti, rect_fem], antagonists: [knee_flexors]}
  ankle_flexors:   {muscles: [tib_ant], antagonists: [ankle_extensors]}
  ankle_extensors: {muscles: [soleus, gastroc], antagonists: [ankle_flexors]}
drives:
  bias: {schedule: {kind: constant, value: 1}, label: bias}
rules:
  # IA interneurons of each group: its muscles' length, its antagonists' IA, its own Renshaw cells,
  # the side's vestibular and load signals, the other side's load
  L_IA:      {source: {role: agonist, population: L}, action: excite, target: {role: agonist, population: IA}, normalize: true}
  IA_IA_ant: {source: {role: agonist, population: IA}, action: inhibit, target: {role: antagonist, population: IA}, normalize: true}
  RC_IA:     {source: {role: agonist, population: RC}, action: inhibit, target: {role: agonist, population: IA}, normalize: true}
  VES_IA:    {source: {role: agonist, population: VES}, action: excite, target: {role: agonist, population: IA}}
  VESv_IA:   {source: {role: agonist, population: VESv}, action: excite, target: {role: agonist, population: IA}}
  LD_IA:     {source: {role: agonist, population: LD}, action: excite, target: {role: agonist, population: IA}}
  LD_IA_com: {source: {role: agonist, population: LD}, action: excite,
              target: {role: agonist, population: IA, side: contralateral}}
  # IB interneurons of each group: its muscles' force, its antagonists' IB
  F_IB:      {source: {role: agonist, population: F}, action: excite, target: {role: agonist, population: IB}, normalize: true}
  IB_IB_ant: {source: {role: agonist, population: IB}, action: inhibit, target: {role: antagonist, population: IB}, normalize: true}
  # motoneurons: monosynaptic length, the antagonist groups' IA, their own groups' IB, Renshaw, a bias
  L_MN:      {source: {role: agonist, population: L}, action: excite, target: {role: agonist, population: MN}}
  IA_MN_ant: {source: {role: agonist, population: IA}, action: inhibit, target: {role: antagonist, population: MN}, normalize: true}
  IB_MN:     {source: {role: agonist, population: IB}, action: inhibit, target: {role: agonist, population: MN}, normalize: true}
  MN_RC:     {source: {role: agonist, population: MN}, action: excite, target: {role: agonist, population: RC}}
  RC_MN:     {source: {role: agonist, population: RC}, action: inhibit, target: {role: agonist, population: MN}}
  bias_MN:   {source: {drive: bias}, action: signed, target: {role: agonist, population: MN}, prior: "0.05~0.05<-1,1>"}
  # the CPG neurons of each side: fed by the flexors' and extensors' length, inhibiting each other,
  # onto the side's flexor and extensor motoneurons
  L_CPG_F:   {source: {role: flexor, population: L}, action: excite, target: {role: flexor, population: CPG_F}, normalize: true}
  L_CPG_E:   {source: {role: extensor, population: L}, action: excite, target: {role: extensor, population: CPG_E}, normalize: true}
  CPG_F_E:   {source: {role: agonist, population: CPG_F}, action: inhibit, target: {role: agonist, population: CPG_E}}
  CPG_E_F:   {source: {role: agonist, population: CPG_E}, action: inhibit, target: {role: agonist, population: CPG_F}}
  CPG_F_MN:  {source: {role: flexor, population: CPG_F}, action: excite, target: {role: flexor, population: MN}}
  CPG_E_MN:  {source: {role: extensor, population: CPG_E}, action: excite, target: {role: extensor, population: MN}}
