"""``roslm train sft``: LoRA supervised fine-tuning on the synthesised dataset, on the CPU.

Loss is on the assistant answer only. Batches group similar lengths to waste little padding. Every
``checkpoint_every`` steps the adapter, optimiser, scheduler and step are saved to
``out/checkpoint``; a rerun with the same ``out`` resumes from there.
"""
from __future__ import annotations

import json
import math
import random
import time
from dataclasses import dataclass, field
from pathlib import Path

from tqdm import tqdm

from .common import IGNORE, encode_pair, load_base, pair_of, read_jsonl, resumable_optimizer, start_run, write_curve

PAD_MULTIPLE = 32


@dataclass
class SFTConfig:
    dataset: str = "data/synth"
    out: str = "runs/sft"
    base: str = ""
    init_adapter: str = ""  # continue from this PEFT adapter (a second stage) instead of a fresh LoRA
    prompt_style: str = "compact"
    rank: int = 16
    alpha: int = 32
    dropout: float = 0.0
    target_modules: list[str] = field(default_factory=lambda: [
        "q_proj", "k_proj", "v_proj", "o_proj", "gate_proj", "up_proj", "down_proj"])
    learning_rate: float = 1e-3
    warmup_steps: int = 20
    epochs: float = 1.0
    batch_size: int = 16
    max_length: int = 512
    max_train_examples: int = 0  # 0: all
    val_examples: int = 200
    bf16: bool = True
    threads: int = 2
    checkpoint_every: int = 25
    seed: int = 0


def batches_by_length(examples: list[dict], batch_size: int, rng: random.Random) -> list[list[dict]]:
    ordered = sorted(examples, key=lambda e: len(e["input_ids"]))
    batches = [ordered[i:i + batch_size] for i in range(0, len(ordered), batch_size)]
    rng.shuffle(batches)
    return batches


def collate(batch: list[dict], pad_id: int):
    import torch

    width = max(len(e["input_ids"]) for e in batch)
    width = -(-width // PAD_MULTIPLE) * PAD_MULTIPLE  # few distinct shapes: CPU kernels are prepared per shape
    ids = torch.full((len(batch), width), pad_id, dtype=torch.long)
    labels = torch.full((len(batch), width), IGNORE, dtype=torch.long)
    mask = torch.zeros((len(batch), width), dtype=torch.long)
    for row, example in enumerate(batch):
        n = len(example["input_ids"])
        ids[row, :n] = torch.tensor(example["input_ids"])
        labels[row, :n] = torch.tensor(example["labels"])
        mask[row, :n] = 1
    return ids, labels, mask


def encode_rows(rows: list[dict], tokenizer, config: SFTConfig) -> list[dict]:
    encoded = [encode_pair(tokenizer, *pair_of(row), config.prompt_style, config.max_length) for row in rows]
    return [e for e in encoded if e is not None]


def lr_at(step: int, total: int, config: SFTConfig) -> float:
    if step < config.warmup_steps:
        return config.learning_rate * (step + 1) / config.warmup_steps
    progress = (step - config.warmup_steps) / max(total - config.warmup_steps, 1)
    return config.learning_rate * (0.1 + 0.9 * 0.5 * (1 + math.cos(math.pi * min(progress, 1.0))))


def mean_loss(model, examples: list[dict], pad_id: int, config: SFTConfig) -> float:
    import torch

    model.eval()
    total, count = 0.0, 0
    with torch.no_grad(), torch.autocast("cpu", dtype=torch.bfloat16, enabled=config.bf16):
        for start in range(0, len(examples), config.batch_size):
            ids, labels, mask = collate(examples[start:start + config.batch_size], pad_id)
            loss = model(input_ids=ids, attention_mask=mask, labels=labels).loss
            tokens = int((labels[:, 1:] != IGNORE).sum())
            total += float(loss) * tokens
            count += tokens
    model.train()
    return total / max(count, 1)


def train(config: SFTConfig) -> Path:
    import torch
    from peft import LoraConfig, PeftModel, get_peft_model

    out, checkpoint = start_run(config)

    model, tokenizer = load_base(config.base)
    pad_id = tokenizer.pad_token_id if tokenizer.pad_token_id is not None else tokenizer.eos_token_id
    rng = random.Random(config.seed)
    train_rows = read_jsonl(Path(config.dataset) / "train.jsonl")
    if config.max_train_examples:
        train_rows = rng.sample(train_rows, min(config.max_train_examples, len(train_rows)))
    val_rows = read_jsonl(Path(config.dataset) / "val.jsonl")[:config.val_examples]
    train_set, val_set = encode_rows(train_rows, tokenizer, config), encode_rows(val_rows, tokenizer, config)

    epoch_batches = math.ceil(len(train_set) / config.batch_size)
    total_steps = max(1, int(epoch_batches * config.epochs))
    schedule: list[list[dict]] = []
    while len(schedule) < total_steps:
        schedule += batches_by_length(train_set, config.batch_size, rng)
    schedule = schedule[:total_steps]

    resume_from = checkpoint if (checkpoint / "adapter_config.json").is_file() else config.init_adapter
    if resume_from:
        model = PeftModel.from_pretrained(model, resume_from, is_trainable=True)
    else:
        model = get_peft_model(model, LoraConfig(r=config.rank, lora_alpha=config.alpha, lora_dropout=config.dropout,
                                                 target_modules=config.target_modules, task_type="CAUSAL_LM"))
    optimizer, start_step, history, _ = resumable_optimizer(model, config.learning_rate, checkpoint)

    model.train()
    progress = tqdm(range(start_step, total_steps), initial=start_step, total=total_steps, desc="sft", unit="step")
    started = time.monotonic()
    for step in progress:
        for group in optimizer.param_groups:
            group["lr"] = lr_at(step, total_steps, config)
        ids, labels, mask = collate(schedule[step], pad_id)
        with torch.autocast("cpu", dtype=torch.bfloat16, enabled=config.bf16):
            loss = model(input_ids=ids, attention_mask=mask, labels=labels).loss
        loss.backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
        optimizer.step()
        optimizer.zero_grad(set_to_none=True)
        history.append({"step": step + 1, "loss": round(float(loss.detach()), 4), "tokens": int(mask.sum()),
                        "lr": optimizer.param_groups[0]["lr"]})
        progress.set_postfix(loss=f"{float(loss.detach()):.3f}")
        if (step + 1) % config.checkpoint_every == 0 or step + 1 == total_steps:
            model.save_pretrained(checkpoint)
            torch.save({"optimizer": optimizer.state_dict(), "step": step + 1, "history": history},
                       checkpoint / "state.pt")
            write_curve(out, "loss", history, "loss", "SFT loss (assistant tokens)")
    elapsed = time.monotonic() - started
    val_loss = mean_loss(model, val_set, pad_id, config) if val_set else None
    model.save_pretrained(out / "adapter")
    summary = {"steps": total_steps, "train_examples": len(train_set), "val_examples": len(val_set),
               "final_train_loss": history[-1]["loss"] if history else None, "val_loss": val_loss,
               "seconds_this_run": round(elapsed, 1), "resumed_from_step": start_step,
               "train_tokens": sum(h["tokens"] for h in history)}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    write_curve(out, "loss", history, "loss", "SFT loss (assistant tokens)")
    return out / "adapter"

