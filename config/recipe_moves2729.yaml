# roslm recipe config/recipe_moves2729.yaml --out runs/moves
#
# Measured, not shipped: config/recipe_moves.yaml with a sixth stage of config/synth_moves11.yaml
# (seed 42), exported as the exact mean of the last three (moves27 to moves29) at rank 32. The
# first five stages are the shipped recipe's, so an output folder that holds them trains one stage.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: moves
stages:
  - name: moves24
    synth: {config: config/synth_moves11.yaml, seed: 37}
    train: config/train_sft.yaml
    set: {init_adapter: config/start_adapter/ro-slm-smollm2-135m-moves-mean2223.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40, checkpoint_every: 10,
          keep_checkpoints: 3, seed: 37}
  - name: moves25
    synth: {config: config/synth_moves11.yaml, seed: 38}
    train: config/train_sft.yaml
    init_from: moves24
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 38}
  - name: moves26
    synth: {config: config/synth_moves11.yaml, seed: 39}
    train: config/train_sft.yaml
    init_from: moves25
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 39}
  - name: moves27
    synth: {config: config/synth_moves11.yaml, seed: 40}
    train: config/train_sft.yaml
    init_from: moves26
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 40}
  - name: moves28
    synth: {config: config/synth_moves11.yaml, seed: 41}
    train: config/train_sft.yaml
    init_from: moves27
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 41}
  - name: moves29
    synth: {config: config/synth_moves11.yaml, seed: 42}
    train: config/train_sft.yaml
    init_from: moves28
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 42}
export:
  adapters: [moves27, moves28, moves29]   # their exact mean
  rank: 32
  out: model.lora.gguf
