# roslm recipe config/recipe_table.yaml --out runs/table
#
# The table answer form (prompt style "table"): the model writes one literal table of steps and the
# runtime completes it with the fixed loop (prompt.TABLE_LOOP). One SFT stage on compositional pairs
# (config/synth_compositional.yaml, 70% compositional sequences, the rest simple tasks and square
# patterns) written as tables, continuing the compositional drone adapter (imported into PEFT). A
# table answer is a fraction of a whole program's tokens, so a step of 8 pairs is quicker.
base: ""                  # the shipped GGUF base (models/default.yaml)
prompt_style: table
stages:
  - name: table
    synth: {config: config/synth_compositional.yaml, seed: 12, program_style: table}
    train: config/train_sft.yaml
    set: {init_adapter: models/ro-slm-smollm2-135m-compositional.lora.gguf, max_train_examples: 1600,
          batch_size: 8, learning_rate: 0.0005, warmup_steps: 6, val_examples: 48, checkpoint_every: 20,
          keep_checkpoints: 3, seed: 12}
export:
  adapters: [table]
  out: model.lora.gguf
