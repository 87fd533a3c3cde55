# dirusso2023_paper_stability_nopush.yaml (no pushes, the 1 % sensor noise) with another draw of
# the noise: seed 1 in place of 0. Scoring a candidate on several draws (a sweep's also_score)
# asks that a slow gait survive the noise, not one sequence of it
# (specs/studies/speed_modulation_slow_seeds.yaml, docs/speed_modulation.md).
netspec: 1
kind: scenario
extends: dirusso2023_paper_stability_nopush.yaml
name: dirusso2023_paper_stability_nopush_seed1
seed: 1
