# roslm recipe config/recipe_rover_mean1516.yaml --out runs/rover_mean1516
#
# The start adapter of config/recipe_rover.yaml (config/start_adapter/ro-slm-smollm2-135m-rover-mean1516.lora.gguf),
# shipped before it: the rover adapter shipped before the rover9/rover10 mean (rover8 at
# rank 32, rebuilt by config/recipe_rover78.yaml and copied to
# config/start_adapter/ro-slm-smollm2-135m-rover-rover8.lora.gguf with its training summary)
# continued on eight stages of 1,200 pairs each: four of config/synth_rover3.yaml (seeds 28 to 31:
# more shapes and mission kinds) and four of config/synth_rover4.yaml (seeds 32 to 35: the rover
# wording's revision 2); the export is the exact mean of the last two, re-factored to rank 32,
# chosen over the means of rover13/rover14 and rover14/rover15 on the rover dev suite
# (docs/results.md, "The rover adapter"). About 10 to 16 minutes a stage on this 2-core CPU.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: rover-compact
profile: rover
stages:
  - name: rover9
    synth: {config: config/synth_rover3.yaml, seed: 28}
    train: config/train_sft.yaml
    set: {init_adapter: config/start_adapter/ro-slm-smollm2-135m-rover-rover8.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48, checkpoint_every: 15,
          keep_checkpoints: 3, seed: 28}
  - name: rover10
    synth: {config: config/synth_rover3.yaml, seed: 29}
    train: config/train_sft.yaml
    init_from: rover9
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48,
          checkpoint_every: 15, keep_checkpoints: 3, seed: 29}
  - name: rover11
    synth: {config: config/synth_rover3.yaml, seed: 30}
    train: config/train_sft.yaml
    init_from: rover10
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48,
          checkpoint_every: 15, keep_checkpoints: 3, seed: 30}
  - name: rover12
    synth: {config: config/synth_rover3.yaml, seed: 31}
    train: config/train_sft.yaml
    init_from: rover11
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48,
          checkpoint_every: 15, keep_checkpoints: 3, seed: 31}
  - name: rover13
    synth: {config: config/synth_rover4.yaml, seed: 32}
    train: config/train_sft.yaml
    init_from: rover12
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48,
          checkpoint_every: 15, keep_checkpoints: 3, seed: 32}
  - name: rover14
    synth: {config: config/synth_rover4.yaml, seed: 33}
    train: config/train_sft.yaml
    init_from: rover13
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48,
          checkpoint_every: 15, keep_checkpoints: 3, seed: 33}
  - name: rover15
    synth: {config: config/synth_rover4.yaml, seed: 34}
    train: config/train_sft.yaml
    init_from: rover14
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48,
          checkpoint_every: 15, keep_checkpoints: 3, seed: 34}
  - name: rover16
    synth: {config: config/synth_rover4.yaml, seed: 35}
    train: config/train_sft.yaml
    init_from: rover15
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48,
          checkpoint_every: 15, keep_checkpoints: 3, seed: 35}
export:
  adapters: [rover15, rover16]   # their exact mean: chosen on the rover dev suite
  rank: 32
  out: model.lora.gguf
