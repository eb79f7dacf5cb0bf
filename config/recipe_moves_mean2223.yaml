# roslm recipe config/recipe_moves_mean2223.yaml --out runs/moves_mean2223
#
# The start adapter of config/recipe_moves.yaml (config/start_adapter/ro-slm-smollm2-135m-moves-mean2223.lora.gguf),
# shipped before it: the adapter shipped before the moves22/moves23 mean (the mean of the
# eighteenth and nineteenth moves stages at rank 32, rebuilt by config/recipe_moves_mean1819.yaml and
# copied to config/start_adapter/ro-slm-smollm2-135m-moves-mean1819.lora.gguf with its training
# summary) continued on four stages of 1,200 fresh pairs each, under the "moves" prompt: two of
# config/synth_moves9.yaml (wording revision 3; seeds 33, 34) and two of config/synth_moves10.yaml
# (wording revision 4, squares and rectangles on the drone's own axes and in the vertical plane;
# seeds 35, 36). The export is the exact mean of the last two, re-factored to rank 32. About 8 to
# 16 minutes a stage on this 2-core CPU.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: moves
stages:
  - name: moves20
    synth: {config: config/synth_moves9.yaml, seed: 33}
    train: config/train_sft.yaml
    set: {init_adapter: config/start_adapter/ro-slm-smollm2-135m-moves-mean1819.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40, checkpoint_every: 10,
          keep_checkpoints: 3, seed: 33}
  - name: moves21
    synth: {config: config/synth_moves9.yaml, seed: 34}
    train: config/train_sft.yaml
    init_from: moves20
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 34}
  - name: moves22
    synth: {config: config/synth_moves10.yaml, seed: 35}
    train: config/train_sft.yaml
    init_from: moves21
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 35}
  - name: moves23
    synth: {config: config/synth_moves10.yaml, seed: 36}
    train: config/train_sft.yaml
    init_from: moves22
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 36}
export:
  adapters: [moves22, moves23]   # their exact mean
  rank: 32
  out: model.lora.gguf
