# dirusso2023_native_stability.yaml without its two pelvis pushes, its 1 % sensor noise kept.
# Why it exists (docs/speed_modulation.md, "The pushes switch the slow solutions' gait"): optimized
# with the pushes, the slow targets' solutions walk at about 0.9 m/s until the backward push at
# 3 s and at the target only after it, so their unperturbed replays miss the target. Optimized here,
# a solution must hold its speed from the start; its robustness to the pushes is then checked by
# replaying it on the stability scenario (specs/studies/speed_modulation_nopush.yaml).
extends: dirusso2023_native_stability.yaml
name: dirusso2023_native_stability_nopush
perturbations: []
