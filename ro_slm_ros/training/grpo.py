"""``roslm train grpo``: GRPO from an SFT adapter with TRL's GRPOTrainer and our reward functions.

Each step samples ``group_size`` programs for one training instruction, scores each with the reward
chosen by name (``rewards.REWARDS``: execution on the simulator, or an LLM judge), normalises the
rewards within the group and takes one policy-gradient step on the completion tokens (one update
per generation, so the clipped ratio is 1; no KL term, TRL's default ``beta=0``). Groups whose
rewards are all equal carry no signal. Checkpoints and resume work as in ``sft.py``;
``rewards.jsonl`` / ``rewards.png`` hold the mean reward per step.
"""
from __future__ import annotations

import json
import random
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from .common import (config_digest, use_bf16, last_checkpoint, load_base, on_cpu, pair_of, read_jsonl, run_files_callback,
                     save_config, set_threads, setting, step_history, write_curve)
from .rewards import make_reward

REWARD_TITLE = "GRPO reward"


@dataclass
class GRPOConfig:
    adapter: str = setting("runs/sft/adapter", "the SFT adapter that GRPO starts from")
    dataset: str = setting("data/synth", "folder with train.jsonl from roslm synth")
    out: str = setting("runs/grpo", "run folder: checkpoints/, adapter/, config.json, rewards.png, summary.json")
    base: str = setting("", "the adapter's base (see SFTConfig.base)")
    prompt_style: str = setting("compact", "system prompt the model sees at inference")
    steps: int = setting(40, "optimiser steps, one instruction each")
    group_size: int = setting(4, "programs sampled per instruction")
    temperature: float = setting(0.9, "sampling temperature")
    max_new_tokens: int = setting(320, "longest sampled program in tokens")
    learning_rate: float = setting(2e-5, "constant learning rate (AdamW, no weight decay)")
    complex_share: float = setting(0.7, "share of steps drawn from square-pattern tasks")
    families: list[str] = setting([], "draw only from these task families (empty: all)")
    reward: str = setting("execution", "reward function by name: execution (simulator, deterministic) or "
                                       "judge (an LLM over an OpenAI-compatible endpoint)")
    judge_base_url: str = setting("", "reward judge: endpoint (or OPENAI_BASE_URL)")
    judge_model: str = setting("default", "reward judge: model name")
    judge_api_key: str = setting("", "reward judge: API key (or OPENAI_API_KEY)")
    precision: str = setting("auto", "auto, bf16 or fp32, as in SFTConfig.precision")
    threads: int = setting(2, "torch CPU threads (ignored on GPUs)")
    checkpoint_every: int = setting(5, "save a resumable checkpoint every N steps")
    keep_checkpoints: int = setting(2, "checkpoints kept on disk (the newest)")
    seed: int = setting(0, "seed of the instruction draw and of sampling")


def pick_prompts(rows: list[dict], config: GRPOConfig, rng: random.Random) -> list[dict]:
    if config.families:
        rows = [r for r in rows if r["meta"]["family"] in config.families]
    simple = [r for r in rows if r["meta"]["family"] == "simple"]
    complex_rows = [r for r in rows if r["meta"]["family"] != "simple"]
    picks = []
    for _ in range(config.steps):
        pool = complex_rows if (complex_rows and (rng.random() < config.complex_share or not simple)) else simple
        picks.append(rng.choice(pool))
    return picks


def prompt_dataset(config: GRPOConfig):
    """One conversational prompt per step, with the columns the reward functions read."""
    from datasets import Dataset

    from ..prompt import chat_messages

    rows = pick_prompts(read_jsonl(Path(config.dataset) / "train.jsonl"), config, random.Random(config.seed))
    records = []
    for row in rows:
        instruction, reference = pair_of(row)
        records.append({"prompt": chat_messages(instruction, config.prompt_style), "instruction": instruction,
                        "reference": reference, "plan": json.dumps(row["meta"]["plan"]),
                        "family": row["meta"]["family"]})
    return Dataset.from_list(records)


def trainer_args(config: GRPOConfig, out: Path):
    from trl import GRPOConfig as TRLGRPOConfig

    return TRLGRPOConfig(
        output_dir=str(out / "checkpoints"),
        per_device_train_batch_size=config.group_size,  # completions: one group of one prompt a step
        num_generations=config.group_size,
        gradient_accumulation_steps=1,
        max_steps=config.steps,
        max_completion_length=config.max_new_tokens,
        temperature=config.temperature,
        top_p=1.0,
        learning_rate=config.learning_rate,
        lr_scheduler_type="constant",
        weight_decay=0.0,
        max_grad_norm=1.0,
        beta=0.0,
        shuffle_dataset=False,  # the draw in pick_prompts is already seeded
        bf16=use_bf16(config.precision),
        use_cpu=on_cpu(),
        gradient_checkpointing=False,
        logging_steps=1,
        save_strategy="steps",
        save_steps=config.checkpoint_every,
        save_total_limit=config.keep_checkpoints,
        report_to="none",
        seed=config.seed,
        dataloader_num_workers=0,
    )


def train(config: GRPOConfig, callbacks: list | None = None) -> Path:
    from peft import PeftModel
    from transformers import set_seed
    from trl import GRPOTrainer

    out = Path(config.out)
    set_threads(config.threads)
    set_seed(config.seed)
    reward_fn, judge = make_reward(config)
    model, tokenizer = load_base(config.base)
    model = PeftModel.from_pretrained(model, config.adapter, is_trainable=True)
    trainer = GRPOTrainer(model=model, reward_funcs=[reward_fn], args=trainer_args(config, out),
                          train_dataset=prompt_dataset(config), processing_class=tokenizer,
                          callbacks=[run_files_callback(config, out, "rewards", "reward", REWARD_TITLE, (-0.05, 1.05)),
                                     *(callbacks or [])])
    if trainer.is_world_process_zero():
        save_config(config, out)
        (out / "config.json").write_text(json.dumps(asdict(config), indent=2) + "\n")
    resume = last_checkpoint(out / "checkpoints")
    started = time.monotonic()
    trainer.train(resume_from_checkpoint=str(resume) if resume else None)
    trainer.save_model(str(out / "adapter"))
    if trainer.is_world_process_zero():
        save_config(config, out / "adapter")
        history = step_history(trainer.state.log_history)
        rewards = [h["reward"] for h in history if "reward" in h]
        half = len(rewards) // 2
        summary = {"steps": trainer.state.global_step,
                   "resumed_from_step": int(resume.name.split("-")[-1]) if resume else 0,
                   "updates": sum(1 for h in history if h.get("frac_reward_zero_std", 0.0) < 1.0),
                   "reward_mean_first_half": _mean(rewards[:half]), "reward_mean_second_half": _mean(rewards[half:]),
                   "seconds_this_run": round(time.monotonic() - started, 1), "config_digest": config_digest(config)}
        if judge is not None:
            summary["judge"] = {"unparsed": judge.unparsed, "failed_calls": judge.failed_calls,
                                "rejected_examples": judge.rejected[:10]}
        (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        write_curve(out, "rewards", history, "reward", REWARD_TITLE, (-0.05, 1.05))
    return out / "adapter"


def _mean(values: list[float]) -> float | None:
    return round(sum(values) / len(values), 4) if values else None
