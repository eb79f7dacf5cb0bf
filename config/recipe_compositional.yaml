# roslm recipe config/recipe_compositional.yaml --out runs/compositional   (make model)
#
# The shipped adapter: the earlier shipped adapter (config/start_adapter/ro-slm-smollm2-135m-sft8-9-mean.lora.gguf,
# trained by the lab curriculum before the dev-suite rule; config/recipe.yaml is that curriculum
# rewritten on TRL) continued on one compositional stage (config/synth_compositional.yaml: 70%
# compositional sequences, the rest simple tasks and square patterns, so the earlier skills are
# replayed). Sized for this 2-core AVX2 CPU: about 51 s a step of 8 pairs in fp32 on a quiet machine,
# so 110 steps are about 95 minutes, plus a minute of synthesis and the export check.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: compact
stages:
  - name: compositional
    synth: {config: config/synth_compositional.yaml, seed: 11}
    train: config/train_sft.yaml
    set: {init_adapter: config/start_adapter/ro-slm-smollm2-135m-sft8-9-mean.lora.gguf, max_train_examples: 880,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 4, val_examples: 32, checkpoint_every: 10,
          keep_checkpoints: 3, seed: 11}
export:
  adapters: [compositional]
  out: model.lora.gguf
