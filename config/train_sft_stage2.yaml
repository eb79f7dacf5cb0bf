# roslm train sft, stage 2: continue the stage-1 adapter (config/train_sft.yaml, trained on the
# dataset of commit 913235b) on the current dataset (computed leg headings, one body-move line,
# 2-12 m distances). Sized to ~40 minutes at the measured ~12 s per step of 16 pairs.
# Settings not listed here keep their defaults (SFTConfig in ro_slm_ros/training/sft.py).
dataset: data/synth
out: runs/sft_stage2
init_adapter: runs/sft/adapter   # its rank, alpha and target modules carry over
learning_rate: 0.0005
warmup_steps: 10
max_train_examples: 3200
seed: 1
