# dirusso2023_paper_stability_unperturbed.yaml simulated for 20 s in place of 10. Scored over 10 s,
# several slow solutions walk the 10 s and fall soon after (fixed CPGs' 0.674 m/s gait at 11.2 s on
# every noise draw): a search scored over 20 s must find a gait that holds its speed, not a slow
# transient (specs/studies/speed_modulation_slow_20s.yaml, docs/speed_modulation.md).
netspec: 1
kind: scenario
extends: dirusso2023_paper_stability_unperturbed.yaml
name: dirusso2023_paper_stability_unperturbed_20s
duration: 20.0
