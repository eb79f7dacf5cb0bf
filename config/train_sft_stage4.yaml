# roslm train sft, stage 4: continue the stage-3 adapter (config/train_sft_stage3.yaml) on a
# dataset tilted toward square patterns with heading rules (config/synth_squares.yaml, seed 1).
# Stage 3 chose the heading rule (travel, opposite, inside) little better than chance, and each
# choice is one or two tokens of a ~170-token program, so more such examples are what it lacked.
# ~30 minutes at ~12 s per step of 16 pairs.
dataset: data/synth_squares
out: runs/sft_stage4
init_adapter: runs/sft_stage3/adapter   # its rank, alpha and target modules carry over
base: ""
prompt_style: compact
learning_rate: 0.0005
warmup_steps: 10
epochs: 1.0
batch_size: 16
max_length: 512
max_train_examples: 2400
val_examples: 200
bf16: true
threads: 2
checkpoint_every: 25
seed: 3
