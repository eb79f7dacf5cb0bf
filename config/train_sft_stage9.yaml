# roslm train sft, stage 9: continue the stage-8 adapter (config/train_sft_stage8.yaml) on
# config/synth_diagonals.yaml with seed 5, now with most figure-8s flown through the crossing and
# the wording forms of this commit. ~30 minutes at ~15 s per step of 16 pairs.
# Settings not listed here keep their defaults (SFTConfig in ro_slm_ros/training/sft.py).
dataset: data/synth_diagonals_s5
out: runs/sft_stage9
init_adapter: runs/sft_stage8/adapter   # its rank, alpha and target modules carry over
learning_rate: 0.0005
warmup_steps: 10
max_train_examples: 1920
seed: 9
