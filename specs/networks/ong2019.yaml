# The reflex controller of Ong, Geijtenbeek, Hicks and Delp 2019 (PLoS Comput Biol 15 e1006993),
# as the paper's repository runs it for its comparison (ong_controller/ong_2019.scone, scenario
# ong_main.scone): SCONE's five-state gait machine, a constant drive per muscle and state group,
# and state-gated muscle and pelvis-tilt reflexes acting directly on the excitations (no neurons).
# Priors and delays from ong_2019.scone; parameter names follow SCONE, so that
# import/initializations/ong_best.par maps one-to-one (docs/ong.md).
netspec: 1
name: ong2019
description: >-
  Geyer-Herr style reflex controller with a five-state gait machine (EarlyStance, LateStance,
  Liftoff, Swing, Landing): feed-forward drives, stretch, velocity and force reflexes, and a
  stance pelvis-tilt PD.
references:
  - Ong CF, Geijtenbeek T, Hicks JL, Delp SL 2019 PLoS Comput Biol 15 e1006993
  - Di Russo A et al. 2023 J. Neural Eng. 20 066006 (its repository's ong_controller/)

sides:
  names:
    right: {suffix: _r}
    left: {suffix: _l}
  share_parameters: true        # SCONE symmetric = 1

# Only the motoneurons' outputs exist (0 here: no rule reaches them); the reflexes add to them.
populations:
  MN: {kind: motor, activation: clip01, label: MN}

# The model's muscle order (gait9dof18musc), which is SCONE's order of the C0 rows. Delays are
# the afferent delays of the reflexes that read each muscle (given per reflex below).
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

gait:
  machine: scone                                 # SCONE GaitStateController
  landing_threshold: 0~0.5<-0.5,0.5>
  stance_load_threshold: 0.1~0.1<0.001,0.5>
  swing_load_threshold: 0.1~0.1<0.001,0.5>
  late_stance_threshold: -0.1~0.05<-0.5,0.5>
  # leg_load_sensor_delay = 0 in the scenario: the load is read undelayed

# One entry per ConditionalController of ong_2019.scone, in its order (the .par's order).
# Quoted priors: a comma ends a value inside a YAML flow mapping.
reflexes:
  feedforward:                                   # FeedForwardController, Polynomial degree 0
    target: ["*"]
    states: [[EarlyStance, LateStance], [Liftoff], [Swing, Landing]]
    constant: 0.05~0.01<0.01,1>
  TA_stance:
    target: [tib_ant]
    states: [EarlyStance, LateStance, Liftoff]
    delay: 0.020
    min: 0.0
    length: {gain: "0.8~0.2<0.0,10.0>", offset: "0.8~0.1<0.5,1.0>", allow_negative: false}
  TA_swing:
    target: [tib_ant]
    states: [Swing]
    delay: 0.020
    min: 0.0
    length: {gain: "2.5~0.2<0.0,10.0>", offset: "0.8~0.1<0.5,1.0>", allow_negative: false}
  TA_landing:
    target: [tib_ant]
    states: [Landing]
    delay: 0.020
    min: 0.0
    length: {gain: "0.4~0.2<0.0,10.0>", offset: "0.8~0.1<0.5,1.0>", allow_negative: false}
  SOL_TA_force:                                  # negative force feedback, whole cycle
    target: [tib_ant]
    source: soleus
    states: [EarlyStance, LateStance, Liftoff, Swing, Landing]
    delay: 0.040
    force: {gain: "-1.0~0.2<-10,0>", allow_negative: true}
  HAMS_stance:
    target: [hamstrings]
    states: [EarlyStance, LateStance]
    delay: 0.005
    length: {gain: "0.4~0.2<0.0,10.0>", offset: "1.1~0.1<0.5,1.1>", allow_negative: false}
    velocity: {gain: "0.2~0.2<0.0,10.0>", allow_negative: false}
  GMAX_stance:
    target: [glut_max]
    states: [EarlyStance, LateStance]
    delay: 0.005
    length: {gain: "0.5~0.2<0.0,10.0>", offset: "1.1~0.1<0.5,1.1>", allow_negative: false}   # SCONE: 1.2~0.1<0.5,1.1>, mean outside its bounds
    velocity: {gain: "0.2~0.2<0.0,10.0>", allow_negative: false}
  VAS_stance:
    target: [vasti]
    states: [EarlyStance, LateStance]
    delay: 0.010
    length: {gain: "0.6~0.2<0.0,10.0>", offset: "0.85~0.1<0.5,0.85>", allow_negative: false}  # SCONE: 1.0~0.1<0.5,0.85>
    velocity: {gain: "0.2~0.2<0.0,10.0>", allow_negative: false}
  SOL_force:                                     # positive force feedback, late stance and liftoff
    target: [soleus]
    states: [LateStance, Liftoff]
    delay: 0.020
    force: {gain: "1.0~0.2<0.0,10.0>", allow_negative: false}
  GAS_force:
    target: [gastroc]
    states: [LateStance, Liftoff]
    delay: 0.020
    force: {gain: "1.0~0.2<0.0,10.0>", allow_negative: false}
  HAMS_pelvis:                                   # DofReflex: KP (P0 - q) + KV (0 - dq)
    target: [hamstrings]
    source: pelvis_tilt
    states: [EarlyStance, LateStance]
    delay: 0.005
    position: {gain: "0.8~0.1<-10,10>", offset: "0~0.1<-0.5,0.5>"}
    velocity: {gain: "0.5~0.1<-10,10>"}
  GMAX_pelvis:
    target: [glut_max]
    source: pelvis_tilt
    states: [EarlyStance, LateStance]
    delay: 0.005
    position: {gain: "0.2~0.1<-10,10>", offset: "0~0.1<-0.5,0.5>"}
    velocity: {gain: "0.7~0.1<-10,10>"}
  ILPSO_pelvis:
    target: [iliopsoas]
    source: pelvis_tilt
    states: [EarlyStance, LateStance]
    delay: 0.005
    position: {gain: "-1.0~0.1<-10,10>", offset: "0~0.1<-0.5,0.5>"}
    velocity: {gain: "-1.0~0.1<-10,10>"}
  ILPSO_liftoff:
    target: [iliopsoas]
    states: [Liftoff]
    delay: 0.005
    min: 0.0
    length: {gain: "1.0~0.2<0.0,10.0>", offset: "0.8~0.1<0.5,1.1>", allow_negative: false}
  RF_liftoff:
    target: [rect_fem]
    states: [Liftoff]
    delay: 0.005
    min: 0.0
    length: {gain: "1.2~0.2<0.0,10.0>", offset: "0.9~0.1<0.5,1.1>", allow_negative: false}
  BFSH_swing:
    target: [bifemsh]
    states: [Swing]
    delay: 0.010
    min: 0.0
    length: {gain: "1.5~0.2<0.0,10.0>", offset: "1.0~0.1<0.5,1.1>", allow_negative: false}
  ILPSO_swing:                                   # states = "Swing, Landing": two instances
    target: [iliopsoas]
    states: [[Swing], [Landing]]
    delay: 0.005
    min: 0.0
    length: {gain: "1.5~0.2<0.0,10.0>", offset: "0.8~0.1<0.5,1.1>", allow_negative: false}
  HAMS_landing:
    target: [hamstrings]
    states: [Landing]
    delay: 0.005
    length: {gain: "0.4~0.2<0.0,10.0>", offset: "1.1~0.1<0.5,1.1>", allow_negative: false}
  GMAX_landing:
    target: [glut_max]
    states: [Landing]
    delay: 0.005
    length: {gain: "0.5~0.2<0.0,10.0>", offset: "1.1~0.1<0.5,1.1>", allow_negative: false}   # SCONE: 1.2~0.1<0.5,1.1>, mean outside its bounds
  VAS_landing:
    target: [vasti]
    states: [Landing]
    delay: 0.010
    length: {gain: "0.6~0.2<0.0,10.0>", offset: "0.85~0.1<0.5,0.85>", allow_negative: false}  # SCONE: 1.0~0.1<0.5,0.85>
