# roslm train sft, stage 2: continue the stage-1 adapter (config/train_sft.yaml, trained on the
# dataset of commit 913235b) on the current dataset (computed leg headings, one body-move line,
# 2-12 m distances). Sized to ~40 minutes at the measured ~12 s per step of 16 pairs.
dataset: data/synth
out: runs/sft_stage2
init_adapter: runs/sft/adapter   # its rank, alpha and target modules carry over
base: ""
prompt_style: compact
learning_rate: 0.0005
warmup_steps: 10
epochs: 1.0
batch_size: 16
max_length: 512
max_train_examples: 3200
val_examples: 200
bf16: true
threads: 2
checkpoint_every: 25
seed: 1
