# A small, valid network: the base that the invalid fixtures next door extend.
# Each fixture changes one thing, so its diagnostic has one unambiguous position.
netspec: 1
name: mini
description: four muscles, two sides, a few reflexes, a CPG and a balance PD

defaults:
  tau: 0.01
  excite: 0.5~0.1<0,2>
  inhibit: -0.5~0.1<-2,0>

sides:
  names:
    right:
      suffix: _r
    left:
      suffix: _l

populations:
  SN_Ia:
    kind: sensory
    receptor: spindle_velocity
    activation: relu
  SN_Ib:
    kind: sensory
    receptor: tendon_force
    activation: relu
  IN_Ia:
    kind: inter
  MN:
    kind: motor
  PF:
    kind: pattern
    activation: identity

muscles:
  soleus:
    role: extensor
    antagonists: [tib_ant]
    delay: 0.02
  tib_ant:
    role: flexor
    antagonists: [soleus]
    delay: 0.02
  vasti:
    role: extensor
    antagonists: [hamstrings]
    delay: 0.01
  hamstrings:
    role: both
    antagonists: [vasti]
    delay: 0.005

rules:
  Ia_mono:
    source: {role: agonist, population: SN_Ia}
    action: excite
    target: {role: agonist, population: MN}
  Ia_to_IN:
    source: {role: agonist, population: SN_Ia}
    action: excite
    target: {role: agonist, population: IN_Ia}
  Ia_recip:
    source: {role: agonist, population: IN_Ia}
    action: inhibit
    target: {role: antagonist, population: MN}
  Ib_ext:
    source: {role: extensor, population: SN_Ib}
    action: excite
    target: {role: extensor, population: MN}

cpg:
  population: PF
  omega: 4.5~0.1<3,7>
  coupling: 1.0
  initial_phase:
    right: 0.0
    left: 3.14
  phase_offset: 0~0.01<-0.5,0.5>
  patterns:
    P0:
      mean: 0.25
      half_width: 0.2
    P1:
      mean: 0.75
      half_width: 0.2
  weights:
    population: MN
    muscles: ["*"]
    prior: 0.1~0.1<-1,1>

balance:
  delay: 0.005
  gate: [EarlyStance, LateStance]
  muscles:
    hamstrings:
      P0: 0~0.1<-0.5,0.5>
      KP: 0.8~0.1<-10,10>
      KV: 0.5~0.1<-10,10>
