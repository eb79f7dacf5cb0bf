# roslm train sft: LoRA SFT of SmolLM2-135M-Instruct on the synthesised dataset, through TRL's SFTTrainer.
# The base config of the recipe's stages (config/recipe.yaml). Every setting and its meaning:
# roslm train sft --print-config. On GPUs: accelerate launch (docs/recipe.md).
# As written (5,600 pairs) it was about an hour on an earlier CPU with bf16 (~250-430 training
# tokens/s); on this 2-core AVX2 CPU in fp32 a step of 16 pairs took about 240 s, so 350 steps is
# about a day here: the recipe trains far fewer pairs.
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
precision: auto          # bf16 autocast only where the hardware has bf16; fp32 on this AVX2 CPU
threads: 2
checkpoint_every: 25
seed: 0
