# Tutorial (docs/tutorial.md, "Populations at other granularities"): one Ib interneuron shared by
# the triceps surae. The gastrocnemius' and the soleus' tendon organs both feed it, and it inhibits
# both motoneurons: a population per muscle group instead of per muscle, on the paper's circuit as
# its fork runs it (the per-muscle Ib interneurons stay).
extends: dirusso2023_native.yaml
name: dirusso2023_native_triceps_Ib
groups:
  triceps_surae: [gastroc, soleus]
populations:
  IN_Ib_TS: {kind: inter, activation: clip01, scope: group, groups: [triceps_surae], label: Ib-TS}
rules:
  Ib_to_triceps_IN:
    source: {role: agonist, population: SN_Ib}
    action: excite
    target: {role: agonist, population: IN_Ib_TS}
  triceps_IN_inhibits_triceps:
    source: {role: agonist, population: IN_Ib_TS}
    action: inhibit
    target: {role: agonist, population: MN}
