# Plant spec imported by `netspec import-osim` from gait9dof18musc_Thelen_20170320.osim.
# Generated: edit the model and re-import rather than editing by hand.
netspec: 1
kind: plant
name: gait9dof18musc_Thelen_20170320
source: gait9dof18musc_Thelen_20170320.osim
semantics: OpenSim 3.3 (model file version 30000); Thelen2003Muscle defaults of OpenSim 3.3 where the file sets
  none
gravity: [0.0, -9.80665, 0.0]
bodies:
  ground:
    mass: 0.0
    com: [0.0, 0.0, 0.0]
    inertia: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  pelvis:
    mass: 11.777
    com: [-0.0707, 0.0, 0.0]
    inertia: [0.1028, 0.0871, 0.0579, 0.0, 0.0, 0.0]
  femur_r:
    mass: 9.3014
    com: [0.0, -0.17, 0.0]
    inertia: [0.1339, 0.0351, 0.1412, 0.0, 0.0, 0.0]
  tibia_r:
    mass: 3.7075
    com: [0.0, -0.1867, 0.0]
    inertia: [0.0504, 0.0051, 0.0511, 0.0, 0.0, 0.0]
  talus_r:
    mass: 0.1
    com: [0.0, 0.0, 0.0]
    inertia: [0.001, 0.001, 0.001, 0.0, 0.0, 0.0]
  calcn_r:
    mass: 1.25
    com: [0.1, 0.03, 0.0]
    inertia: [0.0014, 0.0039, 0.0041, 0.0, 0.0, 0.0]
  toes_r:
    mass: 0.2166
    com: [0.0346, 0.006, -0.0175]
    inertia: [0.0001, 0.0002, 0.0001, 0.0, 0.0, 0.0]
  femur_l:
    mass: 9.3014
    com: [0.0, -0.17, 0.0]
    inertia: [0.1339, 0.0351, 0.1412, 0.0, 0.0, 0.0]
  tibia_l:
    mass: 3.7075
    com: [0.0, -0.1867, 0.0]
    inertia: [0.0504, 0.0051, 0.0511, 0.0, 0.0, 0.0]
  talus_l:
    mass: 0.1
    com: [0.0, 0.0, 0.0]
    inertia: [0.001, 0.001, 0.001, 0.0, 0.0, 0.0]
  calcn_l:
    mass: 1.25
    com: [0.1, 0.03, 0.0]
    inertia: [0.0014, 0.0039, 0.0041, 0.0, 0.0, 0.0]
  toes_l:
    mass: 0.2166
    com: [0.0346, 0.006, 0.0175]
    inertia: [0.0001, 0.0002, 0.0001, 0.0, 0.0, 0.0]
  torso:
    mass: 34.2366
    com: [-0.03, 0.32, 0.0]
    inertia: [1.4745, 0.7555, 1.4314, 0.0, 0.0, 0.0]
  head:
    mass: 0.0
    com: [0.0, 0.0, 0.0]
    inertia: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
joints:
  pelvis:
    name: ground_pelvis
    type: planar
    parent: ground
    child: pelvis
    location_in_parent: [0.0, 0.0, 0.0]
    orientation_in_parent: [0.0, 0.0, 0.0]
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
    coordinates: [pelvis_tilt, pelvis_tx, pelvis_ty]
    transform: []
  femur_r:
    name: hip_r
    type: pin
    parent: pelvis
    child: femur_r
    location_in_parent: [-0.0707, -0.0661, 0.0835]
    orientation_in_parent: [0.0, 0.0, 0.0]
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
    coordinates: [hip_flexion_r]
    transform: []
  tibia_r:
    name: knee_r
    type: custom
    parent: femur_r
    child: tibia_r
    location_in_parent: [0.0, 0.0, 0.0]
    orientation_in_parent: [0.0, 0.0, 0.0]
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
    coordinates: [knee_angle_r]
    transform:
    - kind: rotation
      axis: [0.0, 0.0, 1.0]
      coordinate: knee_angle_r
      function:
        kind: linear
        slope: 1.0
        intercept: 0.0
    - kind: rotation
      axis: [0.0, 1.0, 0.0]
      function:
        kind: constant
        value: 0.0
    - kind: rotation
      axis: [1.0, 0.0, 0.0]
      function:
        kind: constant
        value: 0.0
    - kind: translation
      axis: [1.0, 0.0, 0.0]
      coordinate: knee_angle_r
      function:
        kind: spline
        x: [-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395, 0.490178,
          1.52146, 2.0944]
        y: [-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227, -0.005435, -0.005574, -0.005435,
          -0.00525]
    - kind: translation
      axis: [0.0, 1.0, 0.0]
      coordinate: knee_angle_r
      function:
        kind: spline
        x: [-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944]
        y: [-0.4226, -0.4082, -0.399, -0.3976, -0.3966, -0.395264, -0.396]
    - kind: translation
      axis: [0.0, 0.0, 1.0]
      function:
        kind: constant
        value: 0.0
  talus_r:
    name: ankle_r
    type: pin
    parent: tibia_r
    child: talus_r
    location_in_parent: [0.0, -0.43, 0.0]
    orientation_in_parent: [0.0, 0.0, 0.0]
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
    coordinates: [ankle_angle_r]
    transform: []
  calcn_r:
    name: subtalar_r
    type: weld
    parent: talus_r
    child: calcn_r
    location_in_parent: [-0.04877, -0.04195, 0.00792]
    orientation_in_parent: [0.0, 0.0, 0.0]
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
    coordinates: []
    transform: []
  toes_r:
    name: mtp_r
    type: weld
    parent: calcn_r
    child: toes_r
    location_in_parent: [0.1788, -0.002, 0.00108]
    orientation_in_parent: [0.0, 0.0, 0.0]
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
    coordinates: []
    transform: []
  femur_l:
    name: hip_l
    type: pin
    parent: pelvis
    child: femur_l
    location_in_parent: [-0.0707, -0.0661, -0.0835]
    orientation_in_parent: [0.0, 0.0, 0.0]
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
    coordinates: [hip_flexion_l]
    transform: []
  tibia_l:
    name: knee_l
    type: custom
    parent: femur_l
    child: tibia_l
    location_in_parent: [0.0, 0.0, 0.0]
    orientation_in_parent: [0.0, 0.0, 0.0]
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
    coordinates: [knee_angle_l]
    transform:
    - kind: rotation
      axis: [0.0, 0.0, 1.0]
      coordinate: knee_angle_l
      function:
        kind: linear
        slope: 1.0
        intercept: 0.0
    - kind: rotation
      axis: [0.0, 1.0, 0.0]
      function:
        kind: constant
        value: 0.0
    - kind: rotation
      axis: [1.0, 0.0, 0.0]
      function:
        kind: constant
        value: 0.0
    - kind: translation
      axis: [1.0, 0.0, 0.0]
      coordinate: knee_angle_l
      function:
        kind: spline
        x: [-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395, 0.490178,
          1.52146, 2.0944]
        y: [-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227, -0.005435, -0.005574, -0.005435,
          -0.00525]
    - kind: translation
      axis: [0.0, 1.0, 0.0]
      coordinate: knee_angle_l
      function:
        kind: spline
        x: [-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944]
        y: [-0.4226, -0.4082, -0.399, -0.3976, -0.3966, -0.395264, -0.396]
    - kind: translation
      axis: [0.0, 0.0, 1.0]
      function:
        kind: constant
        value: 0.0
  talus_l:
    name: ankle_l
    type: pin
    parent: tibia_l
    child: talus_l
    location_in_parent: [0.0, -0.43, 0.0]
    orientation_in_parent: [0.0, 0.0, 0.0]
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
    coordinates: [ankle_angle_l]
    transform: []
  calcn_l:
    name: subtalar_l
    type: weld
    parent: talus_l
    child: calcn_l
    location_in_parent: [-0.04877, -0.04195, -0.00792]
    orientation_in_parent: [0.0, 0.0, 0.0]
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
    coordinates: []
    transform: []
  toes_l:
    name: mtp_l
    type: weld
    parent: calcn_l
    child: toes_l
    location_in_parent: [0.1788, -0.002, -0.00108]
    orientation_in_parent: [0.0, 0.0, 0.0]
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
    coordinates: []
    transform: []
  torso:
    name: back
    type: pin
    parent: pelvis
    child: torso
    location_in_parent: [-0.1007, 0.0815, 0.0]
    orientation_in_parent: [0.0, 0.0, 0.0]
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
    coordinates: [lumbar_extension]
    transform: []
  head:
    name: back
    type: weld
    parent: torso
    child: head
    location_in_parent: [0.0, 0.55, 0.0]
    orientation_in_parent: [0.0, 0.0, 0.0]
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, 0.0]
    coordinates: []
    transform: []
coordinates:
  pelvis_tilt:
    motion: rotational
    range: [-1.57079633, 1.57079633]
    default: 0.0
    locked: false
    clamped: false
  pelvis_tx:
    motion: translational
    range: [-5.0, 5.0]
    default: 0.0
    locked: false
    clamped: false
  pelvis_ty:
    motion: translational
    range: [-1.0, 2.0]
    default: 0.0
    locked: false
    clamped: false
  hip_flexion_r:
    motion: rotational
    range: [-2.0943951, 2.0943951]
    default: 0.0
    locked: false
    clamped: false
  knee_angle_r:
    motion: rotational
    range: [-2.0943951, 0.17453293]
    default: 0.0
    locked: false
    clamped: false
  ankle_angle_r:
    motion: rotational
    range: [-1.57079633, 1.57079633]
    default: 0.0
    locked: false
    clamped: false
  hip_flexion_l:
    motion: rotational
    range: [-2.0943951, 2.0943951]
    default: 0.0
    locked: false
    clamped: false
  knee_angle_l:
    motion: rotational
    range: [-2.0943951, 0.17453293]
    default: 0.0
    locked: false
    clamped: false
  ankle_angle_l:
    motion: rotational
    range: [-1.04719755, 1.04719755]
    default: 0.0
    locked: false
    clamped: false
  lumbar_extension:
    motion: rotational
    range: [-1.57079633, 1.57079633]
    default: -0.0872665
    locked: true
    clamped: false
muscles:
  hamstrings_r:
    max_isometric_force: 4105.465574
    optimal_fiber_length: 0.069
    tendon_slack_length: 0.349
    pennation_angle_at_optimal: 0.26179939
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 0.8
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: pelvis
      location: [-0.1192, -0.09747, 0.07151]
    - kind: conditional
      body: tibia_r
      location: [-0.0348, -0.03519, -0.01891]
      coordinate: knee_angle_r
      range: [-0.558505, 0.174533]
    - kind: fixed
      body: tibia_r
      location: [-0.027, -0.04771, -0.01957]
    defaults_used: [KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
  bifemsh_r:
    max_isometric_force: 557.11475409836
    optimal_fiber_length: 0.11
    tendon_slack_length: 0.117
    pennation_angle_at_optimal: 0.40142573
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: femur_r
      location: [0.005, -0.2111, 0.0234]
    - kind: fixed
      body: tibia_r
      location: [-0.0301, -0.036, 0.02943]
    - kind: fixed
      body: tibia_r
      location: [-0.0234, -0.0563, 0.0343]
    defaults_used: [FmaxMuscleStrain, KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
  glut_max_r:
    max_isometric_force: 3337.583607
    optimal_fiber_length: 0.157
    tendon_slack_length: 0.048
    pennation_angle_at_optimal: 0.0
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: pelvis
      location: [-0.1349, 0.0176, 0.0563]
    - kind: fixed
      body: pelvis
      location: [-0.1376, -0.052, 0.0914]
    - kind: fixed
      body: femur_r
      location: [-0.0426, -0.053, 0.0293]
    - kind: fixed
      body: femur_r
      location: [-0.0156, -0.1016, 0.0419]
    defaults_used: [FmaxMuscleStrain, KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
  iliopsoas_r:
    max_isometric_force: 2697.344262
    optimal_fiber_length: 0.117
    tendon_slack_length: 0.13
    pennation_angle_at_optimal: 0.13962634
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: pelvis
      location: [-0.0647, 0.0887, 0.0289]
    - kind: fixed
      body: pelvis
      location: [-0.0238, -0.057, 0.0759]
    - kind: conditional
      body: pelvis
      location: [-0.0288, -0.0805, 0.0816]
      coordinate: hip_flexion_r
      range: [-1.5708, 0.785398]
    - kind: fixed
      body: femur_r
      location: [0.0016, -0.0507, 0.0038]
    - kind: fixed
      body: femur_r
      location: [-0.0188, -0.0597, 0.0104]
    defaults_used: [FmaxMuscleStrain, KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
  rect_fem_r:
    max_isometric_force: 2191.74098360656
    optimal_fiber_length: 0.076
    tendon_slack_length: 0.346
    pennation_angle_at_optimal: 0.08726646
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 1.0
    KshapeActive: 0.45
    KshapePassive: 9.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: pelvis
      location: [-0.0295, -0.0311, 0.0968]
    - kind: conditional
      body: femur_r
      location: [0.0334, -0.403, 0.0019]
      coordinate: knee_angle_r
      range: [-2.61799, -1.45997]
    - kind: moving
      body: tibia_r
      location: [0.0617576, 0.020984, 0.0014]
      coordinate: knee_angle_r
      x:
        kind: spline
        x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533,
          0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944]
        y: [0.0155805, 0.0179938, 0.0275081, 0.0296564, 0.0307615, 0.0365695, 0.0422074, 0.0450902, 0.048391, 0.0534299,
          0.0617576, 0.0617669, 0.0617762, 0.0633083, 0.066994, 0.0733035, 0.0573481]
      y:
        kind: spline
        x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533,
          0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944]
        y: [0.0234116, 0.0237613, 0.0251141, 0.0252795, 0.0253146, 0.0249184, 0.0242373, 0.0238447, 0.0234197, 0.0227644,
          0.020984, 0.0209814, 0.0209788, 0.0205225, 0.0191754, 0.0159554, -0.0673774]
      z:
        kind: spline
        x: [-2.0944, 0.1745]
        y: [0.0014, 0.0014]
    defaults_used: [KshapeActive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle, minimum_activation]
  vasti_r:
    max_isometric_force: 9593.95082
    optimal_fiber_length: 0.099
    tendon_slack_length: 0.102
    pennation_angle_at_optimal: 0.05235988
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 1.0
    KshapeActive: 0.45
    KshapePassive: 9.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: femur_r
      location: [0.029, -0.1924, 0.031]
    - kind: fixed
      body: femur_r
      location: [0.0335, -0.2084, 0.0285]
    - kind: conditional
      body: femur_r
      location: [0.0343, -0.403, 0.0055]
      coordinate: knee_angle_r
      range: [-2.61799, -1.42]
    - kind: moving
      body: tibia_r
      location: [0.0554632, 0.0252923, 0.0018]
      coordinate: knee_angle_r
      x:
        kind: spline
        x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533,
          0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944]
        y: [0.0082733, 0.0106866, 0.0202042, 0.022353, 0.0234583, 0.0292715, 0.0349465, 0.037871, 0.0412569, 0.0465287,
          0.0554632, 0.0554735, 0.0554837, 0.0571717, 0.061272, 0.0684368, 0.0648818]
      y:
        kind: spline
        x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533,
          0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944]
        y: [0.025599, 0.0259487, 0.0273124, 0.0274796, 0.0275151, 0.0271363, 0.0265737, 0.0263073, 0.0261187, 0.0260129,
          0.0252923, 0.0252911, 0.0252898, 0.0250526, 0.0242191, 0.0218288, -0.0685706]
      z:
        kind: spline
        x: [-2.0944, 2.0944]
        y: [0.0018, 0.0018]
    defaults_used: [KshapeActive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle, minimum_activation]
  gastroc_r:
    max_isometric_force: 4690.57377
    optimal_fiber_length: 0.051
    tendon_slack_length: 0.384
    pennation_angle_at_optimal: 0.29670597
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.1
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: femur_r
      location: [-0.019, -0.3929, -0.0235]
    - kind: conditional
      body: femur_r
      location: [-0.03, -0.4022, -0.0258]
      coordinate: knee_angle_r
      range: [-0.785398, 0.174533]
    - kind: fixed
      body: calcn_r
      location: [0.0, 0.031, -0.0053]
    defaults_used: [FmaxMuscleStrain, KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
  soleus_r:
    max_isometric_force: 7924.996721
    optimal_fiber_length: 0.044
    tendon_slack_length: 0.244
    pennation_angle_at_optimal: 0.43633231
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.1
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: tibia_r
      location: [-0.0024, -0.1533, 0.0071]
    - kind: fixed
      body: calcn_r
      location: [0.0, 0.031, -0.0053]
    defaults_used: [FmaxMuscleStrain, KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
  tib_ant_r:
    max_isometric_force: 2116.818162
    optimal_fiber_length: 0.068
    tendon_slack_length: 0.238
    pennation_angle_at_optimal: 0.08726646
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: tibia_r
      location: [0.0179, -0.1624, 0.0115]
    - kind: fixed
      body: tibia_r
      location: [0.0329, -0.3951, -0.0177]
    - kind: fixed
      body: calcn_r
      location: [0.1166, 0.0178, -0.0305]
    defaults_used: [FmaxMuscleStrain, KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
  hamstrings_l:
    max_isometric_force: 4105.465574
    optimal_fiber_length: 0.069
    tendon_slack_length: 0.349
    pennation_angle_at_optimal: 0.26179939
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 0.8
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: pelvis
      location: [-0.1192, -0.09747, -0.07151]
    - kind: conditional
      body: tibia_l
      location: [-0.0348, -0.03519, 0.01891]
      coordinate: knee_angle_l
      range: [-0.558505, 0.174533]
    - kind: fixed
      body: tibia_l
      location: [-0.027, -0.04771, 0.01957]
    defaults_used: [KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
  bifemsh_l:
    max_isometric_force: 557.11475409836
    optimal_fiber_length: 0.11
    tendon_slack_length: 0.117
    pennation_angle_at_optimal: 0.40142573
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: femur_l
      location: [0.005, -0.2111, -0.0234]
    - kind: fixed
      body: tibia_l
      location: [-0.0301, -0.036, -0.02943]
    - kind: fixed
      body: tibia_l
      location: [-0.0234, -0.0563, -0.0343]
    defaults_used: [FmaxMuscleStrain, KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
  glut_max_l:
    max_isometric_force: 3337.583607
    optimal_fiber_length: 0.157
    tendon_slack_length: 0.048
    pennation_angle_at_optimal: 0.0
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: pelvis
      location: [-0.1349, 0.0176, -0.0563]
    - kind: fixed
      body: pelvis
      location: [-0.1376, -0.052, -0.0914]
    - kind: fixed
      body: femur_l
      location: [-0.0426, -0.053, -0.0293]
    - kind: fixed
      body: femur_l
      location: [-0.0156, -0.1016, -0.0419]
    defaults_used: [FmaxMuscleStrain, KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
  iliopsoas_l:
    max_isometric_force: 2697.344262
    optimal_fiber_length: 0.117
    tendon_slack_length: 0.13
    pennation_angle_at_optimal: 0.13962634
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: pelvis
      location: [-0.0647, 0.0887, -0.0289]
    - kind: fixed
      body: pelvis
      location: [-0.0238, -0.057, -0.0759]
    - kind: conditional
      body: pelvis
      location: [-0.0288, -0.0805, -0.0816]
      coordinate: hip_flexion_l
      range: [-1.5708, 0.785398]
    - kind: fixed
      body: femur_l
      location: [0.0016, -0.0507, -0.0038]
    - kind: fixed
      body: femur_l
      location: [-0.0188, -0.0597, -0.0104]
    defaults_used: [FmaxMuscleStrain, KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
  rect_fem_l:
    max_isometric_force: 2191.74098360656
    optimal_fiber_length: 0.076
    tendon_slack_length: 0.346
    pennation_angle_at_optimal: 0.08726646
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 1.0
    KshapeActive: 0.45
    KshapePassive: 9.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: pelvis
      location: [-0.0295, -0.0311, -0.0968]
    - kind: conditional
      body: femur_l
      location: [0.0334, -0.403, -0.0019]
      coordinate: knee_angle_l
      range: [-2.61799, -1.45997]
    - kind: moving
      body: tibia_l
      location: [0.0617576, 0.020984, -0.0014]
      coordinate: knee_angle_l
      x:
        kind: spline
        x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533,
          0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944]
        y: [0.0155805, 0.0179938, 0.0275081, 0.0296564, 0.0307615, 0.0365695, 0.0422074, 0.0450902, 0.048391, 0.0534299,
          0.0617576, 0.0617669, 0.0617762, 0.0633083, 0.066994, 0.0733035, 0.0573481]
      y:
        kind: spline
        x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533,
          0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944]
        y: [0.0234116, 0.0237613, 0.0251141, 0.0252795, 0.0253146, 0.0249184, 0.0242373, 0.0238447, 0.0234197, 0.0227644,
          0.020984, 0.0209814, 0.0209788, 0.0205225, 0.0191754, 0.0159554, -0.0673774]
      z:
        kind: spline
        x: [-2.0944, 0.1745]
        y: [-0.0014, -0.0014]
    defaults_used: [KshapeActive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle, minimum_activation]
  vasti_l:
    max_isometric_force: 9593.95082
    optimal_fiber_length: 0.099
    tendon_slack_length: 0.102
    pennation_angle_at_optimal: 0.05235988
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 1.0
    KshapeActive: 0.45
    KshapePassive: 9.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: femur_l
      location: [0.029, -0.1924, -0.031]
    - kind: fixed
      body: femur_l
      location: [0.0335, -0.2084, -0.0285]
    - kind: conditional
      body: femur_l
      location: [0.0343, -0.403, -0.0055]
      coordinate: knee_angle_l
      range: [-2.61799, -1.42]
    - kind: moving
      body: tibia_l
      location: [0.0554632, 0.0252923, -0.0018]
      coordinate: knee_angle_l
      x:
        kind: spline
        x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533,
          0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944]
        y: [0.0082733, 0.0106866, 0.0202042, 0.022353, 0.0234583, 0.0292715, 0.0349465, 0.037871, 0.0412569, 0.0465287,
          0.0554632, 0.0554735, 0.0554837, 0.0571717, 0.061272, 0.0684368, 0.0648818]
      y:
        kind: spline
        x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533,
          0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944]
        y: [0.025599, 0.0259487, 0.0273124, 0.0274796, 0.0275151, 0.0271363, 0.0265737, 0.0263073, 0.0261187, 0.0260129,
          0.0252923, 0.0252911, 0.0252898, 0.0250526, 0.0242191, 0.0218288, -0.0685706]
      z:
        kind: spline
        x: [-2.0944, 2.0944]
        y: [-0.0018, -0.0018]
    defaults_used: [KshapeActive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle, minimum_activation]
  gastroc_l:
    max_isometric_force: 4690.57377
    optimal_fiber_length: 0.051
    tendon_slack_length: 0.384
    pennation_angle_at_optimal: 0.29670597
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.1
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: femur_l
      location: [-0.019, -0.3929, 0.0235]
    - kind: conditional
      body: femur_l
      location: [-0.03, -0.4022, 0.0258]
      coordinate: knee_angle_l
      range: [-0.785398, 0.174533]
    - kind: fixed
      body: calcn_l
      location: [0.0, 0.031, 0.0053]
    defaults_used: [FmaxMuscleStrain, KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
  soleus_l:
    max_isometric_force: 7924.996721
    optimal_fiber_length: 0.044
    tendon_slack_length: 0.244
    pennation_angle_at_optimal: 0.43633231
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.1
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: tibia_l
      location: [-0.0024, -0.1533, -0.0071]
    - kind: fixed
      body: calcn_l
      location: [0.0, 0.031, 0.0053]
    defaults_used: [FmaxMuscleStrain, KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
  tib_ant_l:
    max_isometric_force: 2116.818162
    optimal_fiber_length: 0.068
    tendon_slack_length: 0.238
    pennation_angle_at_optimal: 0.08726646
    max_contraction_velocity: 15.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.049
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.45
    KshapePassive: 5.0
    Af: 0.25
    Flen: 1.4
    fv_linear_extrap_threshold: 0.95
    maximum_pennation_angle: 1.4706289056333368
    minimum_activation: 0.01
    min_control: 0.0
    max_control: 1.0
    path:
    - kind: fixed
      body: tibia_l
      location: [0.0179, -0.1624, -0.0115]
    - kind: fixed
      body: tibia_l
      location: [0.0329, -0.3951, 0.0177]
    - kind: fixed
      body: calcn_l
      location: [0.1166, 0.0178, 0.0305]
    defaults_used: [FmaxMuscleStrain, KshapeActive, KshapePassive, Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
      minimum_activation]
contact_geometry:
  platform:
    body: ground
    location: [0.0, 0.0, 0.0]
    orientation: [0.0, 0.0, -1.5707963267949]
  r_heel:
    body: calcn_r
    location: [0.03, 0.02, 0.0]
    radius: 0.05
  r_toe1:
    body: toes_r
    location: [0.02, -0.005, -0.026]
    radius: 0.025
  r_toe2:
    body: toes_r
    location: [0.02, -0.005, 0.026]
    radius: 0.025
  l_heel:
    body: calcn_l
    location: [0.03, 0.02, 0.0]
    radius: 0.05
  l_toe1:
    body: toes_l
    location: [0.02, -0.005, -0.026]
    radius: 0.025
  l_toe2:
    body: toes_l
    location: [0.02, -0.005, 0.026]
    radius: 0.025
contact_forces:
  foot_r:
    geometry: [platform, r_heel, r_toe1, r_toe2]
    stiffness: 500000.0
    dissipation: 1.0
    static_friction: 0.8
    dynamic_friction: 0.8
    viscous_friction: 0.0
    transition_velocity: 0.1
    separation: simbody
  foot_l:
    geometry: [platform, l_heel, l_toe1, l_toe2]
    stiffness: 500000.0
    dissipation: 1.0
    static_friction: 0.8
    dynamic_friction: 0.8
    viscous_friction: 0.0
    transition_velocity: 0.1
    separation: simbody
limit_forces:
  HipLimit_r:
    coordinate: hip_flexion_r
    upper_stiffness: 20.0
    upper_limit: 120.0
    lower_stiffness: 20.0
    lower_limit: -30.0
    damping: 0.25
    transition: 10.0
  HipLimit_l:
    coordinate: hip_flexion_l
    upper_stiffness: 20.0
    upper_limit: 120.0
    lower_stiffness: 20.0
    lower_limit: -30.0
    damping: 0.25
    transition: 10.0
  KneeLimit_r:
    coordinate: knee_angle_r
    upper_stiffness: 20.0
    upper_limit: 0.0
    lower_stiffness: 20.0
    lower_limit: -140.0
    damping: 0.25
    transition: 10.0
  KneeLimit_l:
    coordinate: knee_angle_l
    upper_stiffness: 20.0
    upper_limit: 0.0
    lower_stiffness: 20.0
    lower_limit: -140.0
    damping: 0.25
    transition: 10.0
  AnkleLimit_r:
    coordinate: ankle_angle_r
    upper_stiffness: 20.0
    upper_limit: 20.0
    lower_stiffness: 20.0
    lower_limit: -40.0
    damping: 0.25
    transition: 10.0
  AnkleLimit_l:
    coordinate: ankle_angle_l
    upper_stiffness: 20.0
    upper_limit: 20.0
    lower_stiffness: 20.0
    lower_limit: -40.0
    damping: 0.25
    transition: 10.0
notes: ['Limit forces: stiffness in N m/deg and limits in deg, transition in deg, as OpenSim''s CoordinateLimitForce.',
  OpenSim 4.x has the same Thelen2003Muscle defaults but sets min_control to minimum_activation where the file sets
    none.]
