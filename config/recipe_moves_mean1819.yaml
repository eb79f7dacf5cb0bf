# roslm recipe config/recipe_moves_mean1819.yaml --out runs/moves_mean1819
#
# The start adapter of config/recipe_moves_mean2223.yaml (config/start_adapter/ro-slm-smollm2-135m-moves-mean1819.lora.gguf),
# shipped before it: the adapter shipped before the moves10/moves11 mean (the mean of the
# fourth and fifth moves stages at rank 32, rebuilt by config/recipe_moves_mean45.yaml and copied to
# config/start_adapter/ro-slm-smollm2-135m-moves-mean45.lora.gguf with its training summary)
# continued on fourteen stages of 1,200 fresh pairs each, under the "moves" prompt: two of
# config/synth_moves5.yaml's mix (seeds 19, 20), two of config/synth_moves6.yaml (the terse register
# added; seeds 21, 22), two of config/synth_moves7.yaml (wide distances added; seeds 23, 24), four
# of config/synth_moves8.yaml (heights above home, diagonals by bearing, squares by their own sense,
# wording revision 2; seeds 25 to 28) and four of config/synth_moves9.yaml (wording revision 3,
# computed polygon bearings, diamonds; seeds 29 to 32). The export is the exact mean of the last
# two (rank 64), re-factored to rank 32, chosen on the dev suite and the operator dev set over the
# mean of moves16 and moves17 (docs/results.md). About 11 to 14 minutes a stage on this 2-core CPU.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: moves
stages:
  - name: moves6
    synth: {config: config/synth_moves5.yaml, seed: 19}
    train: config/train_sft.yaml
    set: {init_adapter: config/start_adapter/ro-slm-smollm2-135m-moves-mean45.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40, checkpoint_every: 10,
          keep_checkpoints: 3, seed: 19}
  - name: moves7
    synth: {config: config/synth_moves5.yaml, seed: 20}
    train: config/train_sft.yaml
    init_from: moves6
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 20}
  - name: moves8
    synth: {config: config/synth_moves6.yaml, seed: 21}
    train: config/train_sft.yaml
    init_from: moves7
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 21}
  - name: moves9
    synth: {config: config/synth_moves6.yaml, seed: 22}
    train: config/train_sft.yaml
    init_from: moves8
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 22}
  - name: moves10
    synth: {config: config/synth_moves7.yaml, seed: 23}
    train: config/train_sft.yaml
    init_from: moves9
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 23}
  - name: moves11
    synth: {config: config/synth_moves7.yaml, seed: 24}
    train: config/train_sft.yaml
    init_from: moves10
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 24}
  - name: moves12
    synth: {config: config/synth_moves8.yaml, seed: 25}
    train: config/train_sft.yaml
    init_from: moves11
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 25}
  - name: moves13
    synth: {config: config/synth_moves8.yaml, seed: 26}
    train: config/train_sft.yaml
    init_from: moves12
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 26}
  - name: moves14
    synth: {config: config/synth_moves8.yaml, seed: 27}
    train: config/train_sft.yaml
    init_from: moves13
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 27}
  - name: moves15
    synth: {config: config/synth_moves8.yaml, seed: 28}
    train: config/train_sft.yaml
    init_from: moves14
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 28}
  - name: moves16
    synth: {config: config/synth_moves9.yaml, seed: 29}
    train: config/train_sft.yaml
    init_from: moves15
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 29}
  - name: moves17
    synth: {config: config/synth_moves9.yaml, seed: 30}
    train: config/train_sft.yaml
    init_from: moves16
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 30}
  - name: moves18
    synth: {config: config/synth_moves9.yaml, seed: 31}
    train: config/train_sft.yaml
    init_from: moves17
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 31}
  - name: moves19
    synth: {config: config/synth_moves9.yaml, seed: 32}
    train: config/train_sft.yaml
    init_from: moves18
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 32}
export:
  adapters: [moves18, moves19]   # their exact mean
  rank: 32
  out: model.lora.gguf
