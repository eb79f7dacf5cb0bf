# roslm recipe config/recipe_rover2122.yaml --out runs/rover2122
#
# The shipped rover adapter (models/ro-slm-smollm2-135m-rover.lora.gguf, the mean of rover17 and
# rover18; config/recipe_rover.yaml rebuilds it) continued on stages of 1,200 pairs each of
# config/synth_rover7.yaml (the terse register; seeds 40 and 41); the export is the exact mean of
# the two, re-factored to rank 32. About 16 minutes a stage on this 2-core CPU.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: rover-compact
profile: rover
stages:
  - name: rover21
    synth: {config: config/synth_rover7.yaml, seed: 40}
    train: config/train_sft.yaml
    set: {init_adapter: models/ro-slm-smollm2-135m-rover.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48, checkpoint_every: 15,
          keep_checkpoints: 3, seed: 40}
  - name: rover22
    synth: {config: config/synth_rover7.yaml, seed: 41}
    train: config/train_sft.yaml
    init_from: rover21
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48,
          checkpoint_every: 15, keep_checkpoints: 3, seed: 41}
export:
  adapters: [rover21, rover22]   # their exact mean
  rank: 32
  out: model.lora.gguf
