# Slowed conduction (a demyelinating neuropathy): every muscle's sensory delay doubled, on the
# circuit as the paper's SCONE fork runs it (the scenarios dirusso2023_native*.yaml). The paper's
# delays (its Table 1, after neural_delay_testing.txt of its repository) are 5 ms at the hip (and rectus femoris),
# 10 ms at the knee and 20 ms at the ankle; conduction velocity halved makes them 10, 20 and 40 ms.
# The delay lines grow with them (one slot per 1 ms control step); nothing else changes.
#   netspec simulate specs/scenarios/dirusso2023_native.yaml --network specs/pathologies/native/slowed_conduction.yaml \
#       --params results/native_stability/best.par --out out/slowed
extends: ../../examples/dirusso2023_native.yaml
name: dirusso2023_native_slowed_conduction
muscles:
  gastroc: {delay: 0.040}
  soleus: {delay: 0.040}
  tib_ant: {delay: 0.040}
  iliopsoas: {delay: 0.010}
  glut_max: {delay: 0.010}
  hamstrings: {delay: 0.010}
  vasti: {delay: 0.020}
  bifemsh: {delay: 0.020}
  rect_fem: {delay: 0.010}
