# dirusso2023_paper_stability_nopush.yaml (no pushes, the 1 % sensor noise, seed 0) simulated for
# 20 s in place of 10 (specs/studies/speed_modulation_slow_20s.yaml).
netspec: 1
kind: scenario
extends: dirusso2023_paper_stability_nopush.yaml
name: dirusso2023_paper_stability_nopush_20s
duration: 20.0
