# roslm recipe config/recipe_moves_mean45.yaml --out runs/moves_mean45
#
# The start adapter of config/recipe_moves.yaml (config/start_adapter/ro-slm-smollm2-135m-moves-mean45.lora.gguf),
# shipped before it: the mean of the second and third moves stages (config/recipe_moves_mean23.yaml's
# export, copied to config/start_adapter/ro-slm-smollm2-135m-moves-mean23.lora.gguf with its training
# summary; rank 64, the two rank-32 adapters side by side) continued on 1,200 pairs of
# config/synth_moves4.yaml (seed 17: the third stage's mix with more repetitions and fewer shapes),
# then on 1,200 pairs of config/synth_moves5.yaml (seed 18: repeated groups of every shape, worded
# with their scope), both under the "moves" prompt; the export is the exact mean of the two (rank
# 128), re-factored to rank 32. About 13 minutes a stage on this 2-core CPU.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: moves
stages:
  - name: moves4
    synth: {config: config/synth_moves4.yaml, seed: 17}
    train: config/train_sft.yaml
    set: {init_adapter: config/start_adapter/ro-slm-smollm2-135m-moves-mean23.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40, checkpoint_every: 10,
          keep_checkpoints: 3, seed: 17}
  - name: moves5
    synth: {config: config/synth_moves5.yaml, seed: 18}
    train: config/train_sft.yaml
    init_from: moves4
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 18}
export:
  adapters: [moves4, moves5]   # their exact mean: chosen on the dev suite and the operator dev set
  rank: 32                     # re-factored from 128 to one adapter's size (docs/results.md)
  out: model.lora.gguf
