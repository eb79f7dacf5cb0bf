# roslm recipe config/recipe.yaml --out runs/recipe   (or: make model)
#
# The curriculum that builds the shipped adapter from this commit's code: each stage synthesises its
# dataset, trains on it (config/train_sft.yaml plus the stage's `set`), and continues the previous
# stage's adapter; export writes OUT/export/model.lora.gguf and checks it in llama.cpp. Rerunning
# skips finished work and resumes an interrupted stage (docs/recipe.md).
#
# Sized for at most 3 hours on the 2-core AVX2 CPU of this machine, from a short measured run of
# the SmolLM2-135M base through TRL in fp32 (this CPU has no bf16): 237-248 s per step of 16 pairs
# while the machine was shared (load average about 5), so about 120 s per step of 8. 80 steps of
# 8 pairs = 640 pairs is about 160 minutes, plus a few minutes each for synthesis, the end-of-stage
# validation loss and export. That is a small fraction of the earlier lab curriculum (5,600 pairs in
# its first stage alone, on a faster CPU with bf16): on a GPU, scale max_train_examples up (docs/recipe.md).
#
# The stages follow the earlier lab stages (the general mix, then two-square patterns, then the
# diagonal-heavy mix whose stages 8 and 9 make the shipped mean); the data mixes and sizes are a
# proposal to be chosen on the dev suite.
base: ""                  # the shipped GGUF base (models/default.yaml); export needs a GGUF base
prompt_style: compact
stages:
  - name: general         # a fresh LoRA on the general mix (half simple tasks, half square patterns)
    synth: {config: config/synth.yaml, seed: 0}
    train: config/train_sft.yaml
    set: {max_train_examples: 320, batch_size: 8, learning_rate: 0.0008, warmup_steps: 4, val_examples: 16,
          checkpoint_every: 5, seed: 0}
  - name: pairs           # two-square patterns (repeated, reversed, mirrored, shifted, figure-8)
    synth: {config: config/synth_pairs.yaml, seed: 3}
    train: config/train_sft.yaml
    init_from: general
    set: {max_train_examples: 160, batch_size: 8, learning_rate: 0.0005, warmup_steps: 2, val_examples: 16,
          checkpoint_every: 5, seed: 6}
  - name: diagonals       # three times the diagonal moves among the simple tasks, the pairs' square mix
    synth: {config: config/synth_diagonals.yaml, seed: 5}
    train: config/train_sft.yaml
    init_from: pairs
    set: {max_train_examples: 160, batch_size: 8, learning_rate: 0.0005, warmup_steps: 2, val_examples: 16,
          checkpoint_every: 5, seed: 9}
export:
  adapters: [diagonals]   # several names export their exact mean (as the shipped stage-8/9 mean)
  out: model.lora.gguf
