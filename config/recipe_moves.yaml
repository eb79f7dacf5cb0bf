# roslm recipe config/recipe_moves.yaml --out runs/moves   (make model)
#
# The shipped drone adapter: the adapter shipped before the moves24/moves25 mean (the mean of the
# twenty-second and twenty-third moves stages at rank 32, rebuilt by
# config/recipe_moves_mean2223.yaml and copied to
# config/start_adapter/ro-slm-smollm2-135m-moves-mean2223.lora.gguf with its training summary)
# continued on five stages of 1,200 fresh pairs each of config/synth_moves11.yaml (more repetition,
# repeated groups of up to four steps with compass headings among them; seeds 37 to 41) under the
# "moves" prompt. The export is the exact mean of the last three, re-factored to rank 32. About 11
# to 21 minutes a stage on this 2-core CPU.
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
export:
  adapters: [moves26, moves27, moves28]   # their exact mean
  rank: 32
  out: model.lora.gguf
