# roslm train sft, stage 5: continue the stage-4 adapter on the same square-heavy dataset
# (config/synth_squares.yaml, seed 1), drawing another 1,920 pairs with seed 4. 32 minutes here.
# Measured and not shipped (README results).
# Settings not listed here keep their defaults (SFTConfig in ro_slm_ros/training/sft.py).
dataset: data/synth_squares
out: runs/sft_stage5
init_adapter: runs/sft_stage4/adapter   # its rank, alpha and target modules carry over
learning_rate: 0.0005
warmup_steps: 10
max_train_examples: 1920
seed: 4
