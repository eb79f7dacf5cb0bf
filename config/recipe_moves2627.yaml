# roslm recipe config/recipe_moves2627.yaml --out runs/moves   (not shipped: docs/results.md)
#
# The first four of config/recipe_moves.yaml's stages, exported as the exact mean of moves26 and
# moves27 only, re-factored to rank 32. With --out runs/moves it reuses make model's finished
# stages. It scored level with the moves24/moves25 mean on the dev suite with self-correction (206)
# and below it on ../shared/devset (142 against 147), and below the shipped mean of moves26 to
# moves28 on both.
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
export:
  adapters: [moves26, moves27]   # their exact mean
  rank: 32
  out: model.lora.gguf
