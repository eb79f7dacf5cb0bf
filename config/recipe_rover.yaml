# roslm recipe config/recipe_rover.yaml --out runs/rover   (make model-rover)
#
# The shipped rover adapter: the rover adapter shipped before it (the mean of rover15 and rover16
# at rank 32, rebuilt by config/recipe_rover_mean1516.yaml and copied to
# config/start_adapter/ro-slm-smollm2-135m-rover-mean1516.lora.gguf with its training summary)
# continued on stages of 1,200 pairs each of config/synth_rover5.yaml (wording revision 3, weaves,
# corner looks, retraces of compass moves; seeds 36 and 37); the export is the exact mean of the
# two, re-factored to rank 32. About 10 to 16 minutes a stage on this 2-core CPU.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: rover-compact
profile: rover
stages:
  - name: rover17
    synth: {config: config/synth_rover5.yaml, seed: 36}
    train: config/train_sft.yaml
    set: {init_adapter: config/start_adapter/ro-slm-smollm2-135m-rover-mean1516.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48, checkpoint_every: 15,
          keep_checkpoints: 3, seed: 36}
  - name: rover18
    synth: {config: config/synth_rover5.yaml, seed: 37}
    train: config/train_sft.yaml
    init_from: rover17
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48,
          checkpoint_every: 15, keep_checkpoints: 3, seed: 37}
export:
  adapters: [rover17, rover18]   # their exact mean
  rank: 32
  out: model.lora.gguf
