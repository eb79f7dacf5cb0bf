# roslm recipe config/recipe_rover.yaml --out runs/rover   (make model-rover)
#
# The shipped rover adapter: one SFT stage on rover pairs (config/synth_rover.yaml), continuing the
# previous shipped rover adapter, v3 (config/start_adapter/ro-slm-smollm2-135m-rover-v3.lora.gguf:
# 1,200 pairs of seed 22 on v2, which continued the drone adapter; its training summary is beside
# it), imported into PEFT.
# Rover programs are short (a few gv calls), so a step of 8 pairs is quicker than the drone's.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: rover-compact
profile: rover
stages:
  - name: rover
    synth: {config: config/synth_rover.yaml, seed: 23}
    train: config/train_sft.yaml
    set: {init_adapter: config/start_adapter/ro-slm-smollm2-135m-rover-v3.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48, checkpoint_every: 15,
          keep_checkpoints: 3, seed: 23}
export:
  adapters: [rover]
  out: model.lora.gguf
