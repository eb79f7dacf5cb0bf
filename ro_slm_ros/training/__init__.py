"""Stage 2: LoRA SFT (``sft``), GRPO with an execution reward (``grpo``) and GGUF export (``export``)."""
