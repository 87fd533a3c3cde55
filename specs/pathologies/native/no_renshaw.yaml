# ../no_renshaw.yaml on the circuit as the paper's SCONE fork runs it (../../examples/dirusso2023_native.yaml:
# SCONE's gait machine and the 50 ms load-onset phase reset), for scenarios on that network
# (dirusso2023_native*.yaml): a variant must differ from its healthy gait by the lesion alone.
extends: ../no_renshaw.yaml
name: dirusso2023_native_no_renshaw
gait: {machine: scone}
cpg: {reset: load_onset, reset_delay: 0.05, reset_threshold: 0.1}
