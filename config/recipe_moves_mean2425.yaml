# roslm recipe config/recipe_moves_mean2425.yaml --out runs/moves   (the drone adapter shipped before: docs/results.md)
#
# The adapter shipped before it (the mean of the twenty-second and twenty-third moves stages at
# rank 32, rebuilt by config/recipe_moves_mean2223.yaml and copied to
# config/start_adapter/ro-slm-smollm2-135m-moves-mean2223.lora.gguf with its training summary)
# continued on two stages of 1,200 fresh pairs each of config/synth_moves11.yaml (seeds 37, 38)
# under the "moves" prompt; the export is the exact mean of the two, re-factored to rank 32. Its
# stages are the first two of config/recipe_moves.yaml, which reuses them under the same --out.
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
export:
  adapters: [moves24, moves25]   # their exact mean
  rank: 32
  out: model.lora.gguf
