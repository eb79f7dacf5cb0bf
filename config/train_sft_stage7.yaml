# roslm train sft, stage 7: continue the stage-6 adapter (config/train_sft_stage6.yaml) on a
# dataset tilted toward two-square patterns (config/synth_pairs.yaml, seed 3), now with a
# figure-8's second square derived from the first as well (its legs negated or in reverse order).
# ~35 minutes at ~14 s per step of 16 pairs.
# Settings not listed here keep their defaults (SFTConfig in ro_slm_ros/training/sft.py).
dataset: data/synth_pairs
out: runs/sft_stage7
init_adapter: runs/sft_stage6/adapter   # its rank, alpha and target modules carry over
learning_rate: 0.0005
warmup_steps: 10
max_train_examples: 2400
seed: 6
