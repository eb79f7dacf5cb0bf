# roslm recipe config/recipe_compositional2.yaml --out runs/compositional2
#
# A second compositional stage, measured on the dev suite and the operator dev set and not shipped
# (docs/results.md): the shipped compositional drone adapter (imported into PEFT) continued on
# config/synth_compositional2.yaml, the same compositional mix with more shapes, repetitions,
# returns and short plans. Sized for this 2-core CPU: about 34 s a step of 8 pairs on a
# quiet machine and 60-70 s on a busy one, so its 52 steps take 25-60 minutes.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: compact
stages:
  - name: compositional2
    synth: {config: config/synth_compositional2.yaml, seed: 13}
    train: config/train_sft.yaml
    set: {init_adapter: models/ro-slm-smollm2-135m-compositional.lora.gguf, max_train_examples: 520,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 40, checkpoint_every: 10,
          keep_checkpoints: 3, seed: 13}
export:
  adapters: [compositional2]
  out: model.lora.gguf
