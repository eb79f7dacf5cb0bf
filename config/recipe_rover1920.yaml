# roslm recipe config/recipe_rover1920.yaml --out runs/rover1920   (not shipped: docs/results.md)
#
# The shipped rover adapter (models/ro-slm-smollm2-135m-rover.lora.gguf, the mean of rover17 and
# rover18; config/recipe_rover.yaml rebuilds it) continued on stages of 1,200 pairs each of
# config/synth_rover6.yaml (wording revision 4: repeats said "again" a number of times, groups of
# two with their count after them; seeds 38 and 39); the export is the exact mean of the two,
# re-factored to rank 32. It scored below its start on the rover dev suite (95 against 104 with
# self-correction) and was not shipped. About 10 to 12 minutes a stage on this 2-core CPU.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: rover-compact
profile: rover
stages:
  - name: rover19
    synth: {config: config/synth_rover6.yaml, seed: 38}
    train: config/train_sft.yaml
    set: {init_adapter: models/ro-slm-smollm2-135m-rover.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48, checkpoint_every: 15,
          keep_checkpoints: 3, seed: 38}
  - name: rover20
    synth: {config: config/synth_rover6.yaml, seed: 39}
    train: config/train_sft.yaml
    init_from: rover19
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48,
          checkpoint_every: 15, keep_checkpoints: 3, seed: 39}
export:
  adapters: [rover19, rover20]   # their exact mean
  rank: 32
  out: model.lora.gguf
