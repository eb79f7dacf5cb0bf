# roslm train sft, stage 5: continue the stage-4 adapter on the same square-heavy dataset
# (config/synth_squares.yaml, seed 1), drawing another 1,920 pairs with seed 4. 32 minutes here.
# Measured and not shipped (README results).
dataset: data/synth_squares
out: runs/sft_stage5
init_adapter: runs/sft_stage4/adapter   # its rank, alpha and target modules carry over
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
seed: 4
