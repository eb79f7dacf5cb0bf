# roslm train sft, stage 6: continue the stage-4 adapter (config/train_sft_stage4.yaml) on a
# square-heavy dataset in the programs' new square style (config/synth_squares.yaml, seed 2):
# every world square is `legs = [...]` and one `for side in range(4)` loop, and a second square
# described by its relation to the first (the same again, reversed, mirrored) derives its legs from
# the first's in one line. Stage 4 copied the first square's table for such squares and got none of
# the advanced benchmark's High and Very High tasks. ~35 minutes at ~14 s per step of 16 pairs.
# Settings not listed here keep their defaults (SFTConfig in ro_slm_ros/training/sft.py).
dataset: data/synth_squares_s2
out: runs/sft_stage6
init_adapter: runs/sft_stage4/adapter   # its rank, alpha and target modules carry over
learning_rate: 0.0005
warmup_steps: 10
max_train_examples: 2400
seed: 5
