# roslm recipe config/recipe_rover.yaml --out runs/rover   (make model-rover)
#
# The shipped rover adapter: one SFT stage on rover pairs (config/synth_rover.yaml), continuing the
# shipped drone adapter (models/ro-slm-smollm2-135m-compositional.lora.gguf, imported into PEFT), so
# the rover starts from a model that already writes short skill programs after the compact prompt.
# Rover programs are short (a few gv calls), so a step of 8 pairs is quicker than the drone's.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: rover-compact
profile: rover
stages:
  - name: rover
    synth: {config: config/synth_rover.yaml, seed: 21}
    train: config/train_sft.yaml
    set: {init_adapter: models/ro-slm-smollm2-135m-compositional.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48, checkpoint_every: 15,
          keep_checkpoints: 3, seed: 21}
export:
  adapters: [rover]
  out: model.lora.gguf
