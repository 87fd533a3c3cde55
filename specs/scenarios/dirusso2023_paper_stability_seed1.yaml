# dirusso2023_paper_stability.yaml with another random seed: other sensor noise and other initial
# offsets, the same pushes, plant and measures. A second scenario to score candidates on
# (`netspec optimize --also-score`, a sweep's `also_score:`), so that a solution must walk under
# more than the one noise realization it was tuned to (docs/speed_modulation.md).
netspec: 1
kind: scenario
extends: dirusso2023_paper_stability.yaml
name: dirusso2023_paper_stability_seed1
seed: 1
