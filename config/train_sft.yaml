# roslm train sft: LoRA SFT of SmolLM2-135M-Instruct on the synthesised dataset (CPU, 2 threads).
# Sized from a measured ~250-430 training tokens/s: 5,600 pairs of ~240 tokens is about one hour.
dataset: data/synth
out: runs/sft
base: ""                  # empty: the shipped base (models/default.yaml)
prompt_style: compact     # the prompt the gguf source uses at inference with the shipped model
rank: 16
alpha: 32
dropout: 0.0
target_modules: [q_proj, k_proj, v_proj, o_proj, gate_proj, up_proj, down_proj]
learning_rate: 0.0008
warmup_steps: 20
epochs: 1.0
batch_size: 16
max_length: 512
max_train_examples: 5600
val_examples: 200
bf16: true
threads: 2
checkpoint_every: 25
seed: 0
