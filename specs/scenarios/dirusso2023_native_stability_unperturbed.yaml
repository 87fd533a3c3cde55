# dirusso2023_native_stability.yaml without its pushes and its sensor noise: the same plant, the
# same muscle integration (the muscle forces held over the 1 ms control step) and the same
# objective, so that a solution optimized there is replayed on exactly the plant it was found on,
# only unperturbed. The first speed sweep's table replays (specs/studies/speed_modulation_flen18.yaml).
extends: dirusso2023_native_stability.yaml
name: dirusso2023_native_stability_unperturbed
sensor_noise: 0
perturbations: []
