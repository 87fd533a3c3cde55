# The paper's circuit as its SCONE fork runs it, as far as the evidence goes (docs/fidelity.md):
# SCONE's five-state gait machine (the GaitStateController of ong_2019_pelvis_tilt.scone gating the
# balance PD) and the PhaseOscillator's reset: each leg's phase goes to 0 when its load
# (|contact force| / body weight), seen 50 ms late, rises through 0.1, whatever the gait state.
# The 50 ms and the event come from a third-party reading of the fork's source (docs/scone_semantics.md).
extends: dirusso2023_scone_gait.yaml
name: dirusso2023_native
cpg: {reset: load_onset, reset_delay: 0.05, reset_threshold: 0.1}
