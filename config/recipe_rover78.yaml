# roslm recipe config/recipe_rover78.yaml --out runs/rover78
#
# The start adapter of config/recipe_rover.yaml (config/start_adapter/ro-slm-smollm2-135m-rover-rover8.lora.gguf),
# shipped before it: two SFT stages on the mission mix (config/synth_rover2.yaml, seeds 26 and 27),
# the first continuing the mean of the rover stages v5 and v6 (config/recipe_rover_mean56.yaml's
# export, copied to config/start_adapter/ro-slm-smollm2-135m-rover-mean56.lora.gguf with its training
# summary; rank 64, the two rank-32 adapters side by side), the second continuing the first; the
# second stage's adapter is exported at rank 32. Chosen on the rover dev suite (docs/results.md,
# "The first mission stages").
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: rover-compact
profile: rover
stages:
  - name: rover7
    synth: {config: config/synth_rover2.yaml, seed: 26}
    train: config/train_sft.yaml
    set: {init_adapter: config/start_adapter/ro-slm-smollm2-135m-rover-mean56.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48, checkpoint_every: 15,
          keep_checkpoints: 3, seed: 26}
  - name: rover8
    synth: {config: config/synth_rover2.yaml, seed: 27}
    train: config/train_sft.yaml
    init_from: rover7
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48,
          checkpoint_every: 15, keep_checkpoints: 3, seed: 27}
export:
  adapters: [rover8]   # chosen over rover7 and the mean of the two on the rover dev suite
  rank: 32             # re-factored from 64 to the size of the earlier rover adapters (docs/results.md)
  out: model.lora.gguf
