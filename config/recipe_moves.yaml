# roslm recipe config/recipe_moves.yaml --out runs/moves   (make model)
#
# The shipped drone adapter: the compositional adapter (models/ro-slm-smollm2-135m-compositional.lora.gguf,
# built by config/recipe_compositional.yaml) continued on two SFT stages of the moves program style
# (config/synth_moves.yaml, seeds 14 and 15: each body-frame or vertical move is one aw.move call,
# under the "moves" prompt). Sized for this 2-core CPU: the moves programs are short, so a step of
# 8 pairs takes 5-30 s (14 s on average), and each stage of about 145 steps (about 1,150 of its 1,200
# pairs fit in 512 tokens) about 35 minutes, plus a third of a minute of synthesis per stage and
# the export check.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: moves
stages:
  - name: moves1
    synth: {config: config/synth_moves.yaml, seed: 14}
    train: config/train_sft.yaml
    set: {init_adapter: models/ro-slm-smollm2-135m-compositional.lora.gguf, max_train_examples: 1200,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40, checkpoint_every: 10,
          keep_checkpoints: 3, seed: 14}
  - name: moves2
    synth: {config: config/synth_moves.yaml, seed: 15}
    train: config/train_sft.yaml
    init_from: moves1
    set: {max_train_examples: 1200, batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40,
          checkpoint_every: 10, keep_checkpoints: 3, seed: 15}
export:
  adapters: [moves2]
  out: model.lora.gguf
