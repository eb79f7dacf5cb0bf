# roslm train sft, stage 4: continue the stage-3 adapter (config/train_sft_stage3.yaml) on a
# dataset tilted toward square patterns with heading rules (config/synth_squares.yaml, seed 1).
# Stage 3 chose the heading rule (travel, opposite, inside) little better than chance, and each
# choice is one or two tokens of a ~170-token program, so more such examples are what it lacked.
# ~30 minutes at ~12 s per step of 16 pairs.
# Settings not listed here keep their defaults (SFTConfig in ro_slm_ros/training/sft.py).
dataset: data/synth_squares
out: runs/sft_stage4
init_adapter: runs/sft_stage3/adapter   # its rank, alpha and target modules carry over
learning_rate: 0.0005
warmup_steps: 10
max_train_examples: 2400
seed: 3
