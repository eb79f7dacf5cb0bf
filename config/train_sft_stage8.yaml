# roslm train sft, stage 8: continue the stage-7 adapter (config/train_sft_stage7.yaml) on a
# dataset with half simple tasks, three times the diagonal moves among them, and stage 7's
# two-square mix (config/synth_diagonals.yaml, seed 4). ~30 minutes at ~15 s per step of 16 pairs.
dataset: data/synth_diagonals
out: runs/sft_stage8
init_adapter: runs/sft_stage7/adapter   # its rank, alpha and target modules carry over
base: ""
prompt_style: compact
learning_rate: 0.0005
warmup_steps: 10
epochs: 1.0
batch_size: 16
max_length: 512
max_train_examples: 1920
val_examples: 200
bf16: true
threads: 2
checkpoint_every: 25
seed: 7
