# roslm recipe config/recipe_rover_mean56.yaml --out runs/rover_mean56
#
# The start adapter of config/recipe_rover78.yaml (config/start_adapter/ro-slm-smollm2-135m-rover-mean56.lora.gguf),
# shipped before it: two SFT stages on rover pairs (config/synth_rover.yaml, seeds 24 and
# 25), the first continuing the previous shipped rover adapter, v4 (config/start_adapter/ro-slm-smollm2-135m-rover-v4.lora.gguf:
# 1,200 pairs of seed 23 on v3, which goes back through v2 to the drone adapter; its training
# summary is beside it), imported into PEFT, the second continuing the first; the export is the
# exact mean of the two.
# Rover programs are short (a few gv calls), so a step of 8 pairs is quicker than the drone's.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: rover-compact
profile: rover
stages:
  - name: rover
    synth: {config: config/synth_rover.yaml, seed: 24}
    train: config/train_sft.yaml
    set: {init_adapter: config/start_adapter/ro-slm-smollm2-135m-rover-v4.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48, checkpoint_every: 15,
          keep_checkpoints: 3, seed: 24}
  - name: rover2
    synth: {config: config/synth_rover.yaml, seed: 25}
    train: config/train_sft.yaml
    init_from: rover
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48,
          checkpoint_every: 15, keep_checkpoints: 3, seed: 25}
export:
  adapters: [rover, rover2]   # their exact mean: chosen on the rover dev suite
  out: model.lora.gguf
