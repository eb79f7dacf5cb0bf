# roslm recipe config/recipe_rover2324.yaml --out runs/rover2324
#
# The shipped rover adapter (models/ro-slm-smollm2-135m-rover.lora.gguf, the mean of rover17 and
# rover18; config/recipe_rover.yaml rebuilds it) continued on stages of 1,200 pairs each of
# config/synth_rover8.yaml (fewer corner looks, more laps; seeds 42 and 43); the export is the exact mean of
# the two, re-factored to rank 32.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: rover-compact
profile: rover
stages:
  - name: rover23
    synth: {config: config/synth_rover8.yaml, seed: 42}
    train: config/train_sft.yaml
    set: {init_adapter: models/ro-slm-smollm2-135m-rover.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48, checkpoint_every: 15,
          keep_checkpoints: 3, seed: 42}
  - name: rover24
    synth: {config: config/synth_rover8.yaml, seed: 43}
    train: config/train_sft.yaml
    init_from: rover23
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48,
          checkpoint_every: 15, keep_checkpoints: 3, seed: 43}
export:
  adapters: [rover23, rover24]   # their exact mean
  rank: 32
  out: model.lora.gguf
