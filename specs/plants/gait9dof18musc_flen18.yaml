# The plant netspec stated until 2026-12-20: the paper's, except Thelen's Flen (the maximum
# normalized lengthening force) at 1.8, OpenSim 2.x's default, which was taken for OpenSim 3.3's.
# OpenSim 3.3 (SCONE's and opensim-core's) has 1.4, as 4.6 does (netspec/osim.py, docs/fidelity.md).
# Kept because the committed optimizations in results/ were found on it: the scenarios they were
# optimized on name this plant, so that they replay as committed. New work uses gait9dof18musc.yaml.
extends: gait9dof18musc.yaml
name: gait9dof18musc_flen18
muscles:
  hamstrings_r: {Flen: 1.8}
  bifemsh_r: {Flen: 1.8}
  glut_max_r: {Flen: 1.8}
  iliopsoas_r: {Flen: 1.8}
  rect_fem_r: {Flen: 1.8}
  vasti_r: {Flen: 1.8}
  gastroc_r: {Flen: 1.8}
  soleus_r: {Flen: 1.8}
  tib_ant_r: {Flen: 1.8}
  hamstrings_l: {Flen: 1.8}
  bifemsh_l: {Flen: 1.8}
  glut_max_l: {Flen: 1.8}
  iliopsoas_l: {Flen: 1.8}
  rect_fem_l: {Flen: 1.8}
  vasti_l: {Flen: 1.8}
  gastroc_l: {Flen: 1.8}
  soleus_l: {Flen: 1.8}
  tib_ant_l: {Flen: 1.8}
