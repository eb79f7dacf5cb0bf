"""``roslm train grpo``: group relative policy optimisation from the SFT adapter, on the CPU.

Each step samples ``group_size`` programs for one training instruction, rewards each (execution on
the simulator, or an LLM judge), normalises the rewards within the group and takes one policy
gradient step on the completion tokens (one update per sample, so the PPO ratio is 1 and the clipped
objective is the plain advantage-weighted log-likelihood; no KL term, as in TRL's default beta=0).
Groups whose rewards are all equal carry no signal and are skipped.
"""
from __future__ import annotations

import json
import random
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path

from tqdm import tqdm

from ..evaluation.sources import ChatEndpoint
from .common import load_base, pair_of, prompt_ids, read_jsonl, resumable_optimizer, start_run, write_curve
from .rewards import JudgeReward, execution_reward


@dataclass
class GRPOConfig:
    adapter: str = "runs/sft/adapter"
    dataset: str = "data/synth"
    out: str = "runs/grpo"
    base: str = ""
    prompt_style: str = "compact"
    steps: int = 40
    group_size: int = 4
    temperature: float = 0.9
    max_new_tokens: int = 320
    learning_rate: float = 2e-5
    complex_share: float = 0.7  # share of steps drawn from square-pattern tasks
    reward: str = "execution"   # or "judge"
    judge_base_url: str = ""
    judge_model: str = "default"
    judge_api_key: str = ""
    bf16: bool = True
    threads: int = 2
    checkpoint_every: int = 5
    seed: int = 0
    families: list[str] = field(default_factory=list)  # restrict to these families (empty: all)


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


def make_reward(config: GRPOConfig):
    if config.reward == "execution":
        return lambda row, completion: execution_reward(completion, row["meta"]["plan"]), None
    if config.reward == "judge":
        judge = JudgeReward(ChatEndpoint.from_env(config.judge_base_url or None, config.judge_model,
                                                  config.judge_api_key or None))
        return lambda row, completion: judge(*pair_of(row), completion), judge
    raise ValueError(f"unknown reward {config.reward!r}: use 'execution' or 'judge'")


def train(config: GRPOConfig) -> Path:
    import torch
    from peft import PeftModel

    out, checkpoint = start_run(config)
    reward_fn, judge = make_reward(config)

    model, tokenizer = load_base(config.base)
    start_from = checkpoint if (checkpoint / "adapter_config.json").is_file() else Path(config.adapter)
    model = PeftModel.from_pretrained(model, start_from, is_trainable=True)
    optimizer, start_step, history, state = resumable_optimizer(model, config.learning_rate, checkpoint)
    if state is not None:
        torch.set_rng_state(state["torch_rng"])

    prompts = pick_prompts(read_jsonl(Path(config.dataset) / "train.jsonl"), config, random.Random(config.seed))
    eos = tokenizer.eos_token_id
    started = time.monotonic()
    progress = tqdm(range(start_step, config.steps), initial=start_step, total=config.steps, desc="grpo", unit="step")
    for step in progress:
        row = prompts[step]
        instruction, _ = pair_of(row)
        prompt = torch.tensor([prompt_ids(tokenizer, instruction, config.prompt_style)])
        model.eval()
        with torch.no_grad():  # fp32: under bf16 autocast every new cache length re-prepares CPU kernels
            sampled = model.generate(prompt, do_sample=True, temperature=config.temperature, top_p=1.0,
                                     max_new_tokens=config.max_new_tokens, num_return_sequences=config.group_size,
                                     eos_token_id=eos, pad_token_id=eos)
        completions = sampled[:, prompt.shape[1]:]
        texts = [tokenizer.decode(c, skip_special_tokens=True) for c in completions]
        rewards = [reward_fn(row, text) for text in texts]
        spread = statistics.pstdev(rewards)
        record = {"step": step + 1, "reward_mean": round(statistics.fmean(rewards), 4),
                  "solved": sum(r == 1.0 for r in rewards), "family": row["meta"]["family"], "updated": spread > 0}
        if spread > 0:
            mean = statistics.fmean(rewards)
            advantages = torch.tensor([(r - mean) / (spread + 1e-4) for r in rewards])
            # completion mask: tokens up to and including the first end-of-turn
            is_eos = completions == eos
            after_eos = (is_eos.cumsum(dim=1) - is_eos.long()) > 0
            mask = (~after_eos).float()
            model.train()
            with torch.autocast("cpu", dtype=torch.bfloat16, enabled=config.bf16):
                logits = model(input_ids=sampled, attention_mask=torch.cat(
                    [torch.ones_like(prompt).expand(config.group_size, -1), mask.long()], dim=1)).logits
            logits = logits[:, prompt.shape[1] - 1:-1].float()
            log_probs = torch.log_softmax(logits, dim=-1).gather(-1, completions.unsqueeze(-1)).squeeze(-1)
            loss = -((log_probs * advantages.unsqueeze(1)) * mask).sum() / mask.sum()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
            optimizer.step()
            optimizer.zero_grad(set_to_none=True)
            record["loss"] = round(loss.item(), 4)
        history.append(record)
        window = history[-10:]
        progress.set_postfix(reward=f"{statistics.fmean(h['reward_mean'] for h in window):.2f}")
        if (step + 1) % config.checkpoint_every == 0 or step + 1 == config.steps:
            model.save_pretrained(checkpoint)
            torch.save({"optimizer": optimizer.state_dict(), "step": step + 1, "history": history,
                        "torch_rng": torch.get_rng_state()}, checkpoint / "state.pt")
            write_curve(out, "rewards", history, "reward_mean", "GRPO reward", (-0.05, 1.05))
    model.save_pretrained(out / "adapter")
    summary = {"steps": config.steps, "updates": sum(h["updated"] for h in history),
               "reward_mean_first_half": _mean_reward(history[:len(history) // 2]),
               "reward_mean_second_half": _mean_reward(history[len(history) // 2:]),
               "seconds_this_run": round(time.monotonic() - started, 1), "resumed_from_step": start_step}
    if judge is not None:
        summary["judge"] = {"unparsed": judge.unparsed, "failed_calls": judge.failed_calls,
                            "rejected_examples": judge.rejected[:10]}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    write_curve(out, "rewards", history, "reward_mean", "GRPO reward", (-0.05, 1.05))
    return out / "adapter"


def _mean_reward(rows: list[dict]) -> float | None:
    return round(statistics.fmean(r["reward_mean"] for r in rows), 4) if rows else None

