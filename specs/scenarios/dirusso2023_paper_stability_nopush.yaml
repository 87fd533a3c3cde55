# dirusso2023_paper_stability.yaml without its two pelvis pushes, its 1 % sensor noise kept: the
# paper's plant's version of dirusso2023_native_stability_nopush.yaml. Optimized with the pushes,
# the slow targets' solutions walk at their target only after the backward push at 3 s and about
# 0.95 m/s without it (docs/speed_modulation.md); optimized here, a solution must hold its speed
# from the start (specs/studies/speed_modulation_nopush_paper.yaml).
netspec: 1
kind: scenario
extends: dirusso2023_paper_stability.yaml
name: dirusso2023_paper_stability_nopush
perturbations: []
