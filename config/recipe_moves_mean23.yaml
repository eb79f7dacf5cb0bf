# roslm recipe config/recipe_moves_mean23.yaml --out runs/moves_mean23
#
# The start adapter of config/recipe_moves_mean45.yaml (config/start_adapter/ro-slm-smollm2-135m-moves-mean23.lora.gguf),
# shipped before it: the compositional adapter (models/ro-slm-smollm2-135m-compositional.lora.gguf,
# built by config/recipe_compositional.yaml) continued on three SFT stages of the moves program
# style (config/synth_moves.yaml, seeds 14 and 15, then config/synth_moves3.yaml, seed 16, with more
# returns: each body-frame or vertical move is one aw.move call, under the "moves" prompt), and
# exports the mean of the second and third stages' adapters. Sized for this 2-core CPU: the moves
# programs are short, so a step of 8 pairs takes 5-30 s (13-15 s on average), and each stage of
# about 145 steps (about 1,150 of its 1,200 pairs fit in 512 tokens) 32-36 minutes, plus a third
# of a minute of synthesis per stage and a minute of export.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: moves
stages:
  - name: moves1
    synth: {config: config/synth_moves.yaml, seed: 14}
    train: config/train_sft.yaml
    set: {init_adapter: models/ro-slm-smollm2-135m-compositional.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40, checkpoint_every: 10,
          keep_checkpoints: 3, seed: 14}
  - name: moves2
    synth: {config: config/synth_moves.yaml, seed: 15}
    train: config/train_sft.yaml
    init_from: moves1
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 15}
  - name: moves3
    synth: {config: config/synth_moves3.yaml, seed: 16}
    train: config/train_sft.yaml
    init_from: moves2
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 16}
export:
  adapters: [moves2, moves3]   # their exact mean: chosen on the dev suite and the operator dev set
  out: model.lora.gguf
