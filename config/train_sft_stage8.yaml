# roslm train sft, stage 8: continue the stage-7 adapter (config/train_sft_stage7.yaml) on a
# dataset with half simple tasks, three times the diagonal moves among them, and stage 7's
# two-square mix (config/synth_diagonals.yaml, seed 4). ~30 minutes at ~15 s per step of 16 pairs.
# Settings not listed here keep their defaults (SFTConfig in ro_slm_ros/training/sft.py).
dataset: data/synth_diagonals
out: runs/sft_stage8
init_adapter: runs/sft_stage7/adapter   # its rank, alpha and target modules carry over
learning_rate: 0.0005
warmup_steps: 10
max_train_examples: 1920
seed: 7
