"""``roslm train sft``: LoRA supervised fine-tuning on the synthesised dataset, with TRL's SFTTrainer.

The same config runs on this 2-core CPU (one process) and on GPUs under ``accelerate launch``
(``batch_size`` is per device: the optimiser sees ``batch_size x grad_accum x processes`` pairs a
step). Loss is on the assistant answer only; batches group similar lengths to waste little
padding. Every ``checkpoint_every`` steps TRL writes ``out/checkpoints/checkpoint-N`` (adapter,
optimiser, scheduler, RNG, trainer state) and this module adds the resolved config to it; a rerun
with the same ``out`` resumes from the newest one. ``out/config.json``, ``loss.jsonl``,
``loss.png`` and ``summary.json`` sit next to the final ``out/adapter``.
"""
from __future__ import annotations

import json
import random
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from ..prompt import chat_messages
from .common import (config_digest, use_bf16, encode_pair, last_checkpoint, load_base, on_cpu, pair_of, read_jsonl,
                     run_files_callback, save_config, set_threads, setting, step_history, write_curve)
from .export import import_adapter

LOSS_TITLE = "SFT loss (assistant tokens)"


@dataclass
class SFTConfig:
    # -- data ----------------------------------------------------------------------------------
    dataset: str = setting("data/synth", "folder with train.jsonl and val.jsonl from roslm synth")
    out: str = setting("runs/sft", "run folder: checkpoints/, adapter/, config.json, loss.png, summary.json")
    max_train_examples: int = setting(0, "train on this many pairs drawn with seed (0: all)")
    val_examples: int = setting(200, "validation loss on the first N val pairs at the end (0: none)")
    max_length: int = setting(512, "pairs longer than this many tokens are dropped, not cut")
    prompt_style: str = setting("compact", "system prompt the model sees at inference (ro_slm_ros/prompt.py)")
    # -- model ---------------------------------------------------------------------------------
    base: str = setting("", "empty: the shipped GGUF base (models/default.yaml); or a GGUF path, "
                            "pip:<package>/<file>, or an HF checkpoint folder or hub id (a larger base)")
    init_adapter: str = setting("", "continue this adapter instead of a fresh LoRA (its rank, alpha and target "
                                    "modules carry over): a PEFT folder (a later stage) or a llama.cpp LoRA "
                                    ".gguf, imported into out/init_adapter")
    rank: int = setting(16, "LoRA rank r")
    alpha: int = setting(32, "LoRA alpha: the update is scaled by alpha / r")
    dropout: float = setting(0.0, "LoRA dropout")
    target_modules: list[str] = setting(["q_proj", "k_proj", "v_proj", "o_proj", "gate_proj", "up_proj", "down_proj"],
                                        "linear layers that get a LoRA")
    # -- optimisation --------------------------------------------------------------------------
    learning_rate: float = setting(1e-3, "peak learning rate (AdamW, no weight decay, gradients clipped at 1)")
    min_lr_ratio: float = setting(0.1, "the cosine schedule ends at this share of the peak")
    warmup_steps: int = setting(20, "linear warm-up steps")
    epochs: float = setting(1.0, "passes over the drawn pairs (fractions allowed)")
    max_steps: int = setting(0, "stop after this many optimiser steps (0: epochs decide)")
    batch_size: int = setting(16, "pairs per device per forward pass")
    grad_accum: int = setting(1, "forward passes per optimiser step")
    precision: str = setting("auto", "auto: bf16 autocast where the hardware has bf16 (recent GPUs, CPUs with "
                                     "AVX512-BF16 or AMX), else fp32; or bf16, or fp32. Weights stay fp32")
    gradient_checkpointing: bool = setting(False, "recompute activations in backward: less memory, slower "
                                                  "(for large bases on GPUs)")
    pad_to_multiple_of: int = setting(32, "pad batches to a multiple of this length: few shapes, so CPU "
                                          "kernels are prepared a few times only (0: no padding)")
    # -- run -----------------------------------------------------------------------------------
    threads: int = setting(2, "torch CPU threads (ignored on GPUs)")
    checkpoint_every: int = setting(25, "save a resumable checkpoint every N steps")
    keep_checkpoints: int = setting(2, "checkpoints kept on disk (the newest)")
    logging_steps: int = setting(1, "log loss and learning rate every N steps")
    seed: int = setting(0, "seed of the pair draw, the batch order and the LoRA initialisation")


def encode_rows(rows: list[dict], tokenizer, config: SFTConfig) -> list[dict]:
    encoded = [encode_pair(tokenizer, *pair_of(row), config.prompt_style, config.max_length) for row in rows]
    return [e for e in encoded if e is not None]


def datasets(config: SFTConfig, tokenizer):
    """Tokenised train and val sets (``input_ids`` and ``labels``: TRL uses them as they are)."""
    from datasets import Dataset

    train_rows = read_jsonl(Path(config.dataset) / "train.jsonl")
    if config.max_train_examples:
        train_rows = random.Random(config.seed).sample(train_rows, min(config.max_train_examples, len(train_rows)))
    val_rows = read_jsonl(Path(config.dataset) / "val.jsonl")[:config.val_examples]
    # a table answer under a whole-program prompt (or the reverse) would train a model that the
    # runtime then completes wrongly
    expected = chat_messages("", config.prompt_style)[0]["content"]
    if any(row["messages"][0]["content"] != expected for row in train_rows + val_rows):
        raise ValueError(f"{config.dataset} was written under another system prompt than prompt_style "
                         f"{config.prompt_style!r}: synthesise it with the matching program_style")
    train_set = encode_rows(train_rows, tokenizer, config)
    val_set = encode_rows(val_rows, tokenizer, config)
    if not train_set:
        raise ValueError(f"no training pairs of at most {config.max_length} tokens in {config.dataset}")
    return Dataset.from_list(train_set), (Dataset.from_list(val_set) if val_set else None)


def trainer_args(config: SFTConfig, out: Path):
    from trl import SFTConfig as TRLSFTConfig

    return TRLSFTConfig(
        output_dir=str(out / "checkpoints"),
        per_device_train_batch_size=config.batch_size,
        per_device_eval_batch_size=config.batch_size,
        gradient_accumulation_steps=config.grad_accum,
        num_train_epochs=config.epochs,
        max_steps=config.max_steps or -1,
        learning_rate=config.learning_rate,
        lr_scheduler_type="cosine_with_min_lr",
        lr_scheduler_kwargs={"min_lr_rate": config.min_lr_ratio},
        warmup_steps=config.warmup_steps,
        weight_decay=0.0,
        max_grad_norm=1.0,
        bf16=use_bf16(config.precision),
        use_cpu=on_cpu(),
        gradient_checkpointing=config.gradient_checkpointing,
        max_length=config.max_length,
        pad_to_multiple_of=config.pad_to_multiple_of or None,
        train_sampling_strategy="group_by_length",
        logging_steps=config.logging_steps,
        logging_first_step=True,
        save_strategy="steps",
        save_steps=config.checkpoint_every,
        save_total_limit=config.keep_checkpoints,
        eval_strategy="no",
        report_to="none",
        seed=config.seed,
        data_seed=config.seed,
        dataloader_num_workers=0,
    )


def model_to_train(config: SFTConfig):
    """The base with a fresh LoRA config for TRL to apply, or with ``init_adapter`` loaded trainable."""
    from peft import LoraConfig, PeftModel

    model, tokenizer = load_base(config.base)
    if config.init_adapter:
        adapter = Path(config.init_adapter)
        if adapter.suffix == ".gguf":
            adapter = import_adapter(adapter, config.base, Path(config.out) / "init_adapter")
        return PeftModel.from_pretrained(model, str(adapter), is_trainable=True), tokenizer, None
    lora = LoraConfig(r=config.rank, lora_alpha=config.alpha, lora_dropout=config.dropout,
                      target_modules=list(config.target_modules), task_type="CAUSAL_LM")
    return model, tokenizer, lora


def trainer_class():
    """TRL's SFTTrainer; off GPUs, with the loss that the model itself computes.

    TRL computes the loss with a chunked log-probability kernel that never builds the full logits:
    a memory win with Triton on GPUs, but on this CPU about 25% slower a step than the model's own
    cross-entropy over the same labels (5.2 against 4.1 s on the tiny test model), which is the
    same loss.
    """
    from transformers import Trainer
    from trl import SFTTrainer

    class RoslmSFTTrainer(SFTTrainer):
        def compute_loss(self, model, inputs, return_outputs=False, num_items_in_batch=None):
            if self.accelerator.device.type in ("cuda", "xpu"):
                return super().compute_loss(model, inputs, return_outputs, num_items_in_batch)
            return Trainer.compute_loss(self, model, inputs, return_outputs, num_items_in_batch)

    return RoslmSFTTrainer


def train(config: SFTConfig, callbacks: list | None = None) -> Path:
    """Train (or resume) the run in ``config.out``; returns the final adapter folder."""
    from transformers import set_seed

    out = Path(config.out)
    set_threads(config.threads)
    set_seed(config.seed)
    model, tokenizer, lora = model_to_train(config)
    train_set, val_set = datasets(config, tokenizer)
    trainer = trainer_class()(model=model, args=trainer_args(config, out), train_dataset=train_set,
                              processing_class=tokenizer, peft_config=lora,
                              callbacks=[run_files_callback(config, out, "loss", "loss", LOSS_TITLE), *(callbacks or [])])
    if trainer.is_world_process_zero():
        save_config(config, out)
        (out / "config.json").write_text(json.dumps(asdict(config), indent=2) + "\n")
    resume = last_checkpoint(out / "checkpoints")
    started = time.monotonic()
    result = trainer.train(resume_from_checkpoint=str(resume) if resume else None)
    elapsed = time.monotonic() - started
    val_loss = trainer.evaluate(val_set)["eval_loss"] if val_set is not None else None
    trainer.save_model(str(out / "adapter"))
    if trainer.is_world_process_zero():
        save_config(config, out / "adapter")
        history = step_history(trainer.state.log_history)
        resumed_from = int(resume.name.split("-")[-1]) if resume else 0
        losses = [h["loss"] for h in history if "loss" in h]
        summary = {"steps": trainer.state.global_step, "resumed_from_step": resumed_from,
                   "train_examples": len(train_set), "val_examples": len(val_set) if val_set is not None else 0,
                   "first_train_loss": losses[0] if losses else None,
                   "final_train_loss": losses[-1] if losses else None, "val_loss": val_loss,
                   "train_loss_this_run": result.training_loss,
                   "seconds_this_run": round(elapsed, 1),
                   "seconds_per_step_this_run": round(elapsed / max(trainer.state.global_step - resumed_from, 1), 2),
                   "train_tokens": int(trainer.state.num_input_tokens_seen or 0) or None,
                   "config_digest": config_digest(config)}
        (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        write_curve(out, "loss", history, "loss", LOSS_TITLE)
    return out / "adapter"
