# roslm train sft, stage 3: continue the stage-2 adapter (config/train_sft_stage2.yaml, trained on
# the dataset of commit 403dd39) on the current dataset: the inside rule as "face the next leg",
# and broader real-world wording (frames stated before a clause, more heading and diagonal
# phrasings, contrasting heading-rule phrases). ~40 minutes at ~12 s per step of 16 pairs.
# Settings not listed here keep their defaults (SFTConfig in ro_slm_ros/training/sft.py).
dataset: data/synth
out: runs/sft_stage3
init_adapter: runs/sft_stage2/adapter   # its rank, alpha and target modules carry over
learning_rate: 0.0005
warmup_steps: 10
max_train_examples: 3200
seed: 2
