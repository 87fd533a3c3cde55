# dirusso2023_paper_stability.yaml without its pushes and its sensor noise: the paper's plant at the
# same steps and the same objective, so that a solution optimized there is replayed on exactly the
# plant it was found on, only unperturbed. The speed sweep's table replays
# (specs/studies/speed_modulation.yaml).
netspec: 1
kind: scenario
extends: dirusso2023_paper_stability.yaml
name: dirusso2023_paper_stability_unperturbed
sensor_noise: 0
perturbations: []
