"""What SFT, GRPO and export share: the base model from its shipped GGUF, the chat encoding, configs."""
from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path
from typing import Any, TypeVar

import yaml

from .. import config as params_config
from ..prompt import chat_messages

T = TypeVar("T")
IGNORE = -100


def load_config(cls: type[T], path: Path | None, overrides: dict[str, Any] | None = None) -> T:
    """A dataclass config from YAML; unknown keys are an error."""
    raw = (yaml.safe_load(Path(path).read_text()) if path else None) or {}
    raw.update(overrides or {})
    return params_config.settings_dataclass(cls, raw, cls.__name__)


def base_gguf(base: str) -> Path:
    """A GGUF path or ``pip:<package>/<file>``; empty means the shipped default base."""
    if not base:
        return params_config.model_choice(params_config.load_params(None)).path
    return params_config.resolve_model_file(base)


def load_base(base: str, dtype=None):
    """The base model, dequantised from its GGUF through transformers, and its tokenizer."""
    import torch
    from transformers import AutoModelForCausalLM, AutoTokenizer

    path = base_gguf(base)
    tokenizer = AutoTokenizer.from_pretrained(path.parent, gguf_file=path.name)
    model = AutoModelForCausalLM.from_pretrained(path.parent, gguf_file=path.name, dtype=dtype or torch.float32)
    return model, tokenizer


def start_run(config) -> tuple[Path, Path]:
    """Seed and threads from the config, ``out/config.json`` written; returns ``out`` and its checkpoint folder."""
    import torch

    torch.manual_seed(config.seed)
    torch.set_num_threads(config.threads)
    out = Path(config.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "config.json").write_text(json.dumps(asdict(config), indent=2) + "\n")
    return out, out / "checkpoint"


def resumable_optimizer(model, learning_rate: float, checkpoint: Path):
    """AdamW over the trainable weights, restored from ``checkpoint/state.pt`` if there is one.

    Returns the optimizer, the step to start from, the history so far and the saved state (or None).
    """
    import torch

    optimizer = torch.optim.AdamW([p for p in model.parameters() if p.requires_grad], lr=learning_rate,
                                  weight_decay=0.0)
    if not (checkpoint / "state.pt").is_file():
        return optimizer, 0, [], None
    state = torch.load(checkpoint / "state.pt", weights_only=False)
    optimizer.load_state_dict(state["optimizer"])
    return optimizer, state["step"], state["history"], state


def prompt_ids(tokenizer, instruction: str, prompt_style: str) -> list[int]:
    """Token ids of the chat prompt up to the assistant turn, as the gguf source renders it."""
    text = tokenizer.apply_chat_template(chat_messages(instruction, prompt_style), tokenize=False,
                                         add_generation_prompt=True)
    return tokenizer(text, add_special_tokens=False)["input_ids"]


def encode_pair(tokenizer, instruction: str, code: str, prompt_style: str, max_length: int) -> dict | None:
    """input_ids with labels on the assistant answer (and its end-of-turn token) only."""
    prompt = prompt_ids(tokenizer, instruction, prompt_style)
    answer = tokenizer(code.rstrip("\n") + tokenizer.eos_token, add_special_tokens=False)["input_ids"]
    ids = prompt + answer
    if len(ids) > max_length:
        return None
    return {"input_ids": ids, "labels": [IGNORE] * len(prompt) + answer}


def read_jsonl(path: Path) -> list[dict]:
    return [json.loads(line) for line in Path(path).read_text().splitlines() if line.strip()]


def pair_of(row: dict) -> tuple[str, str]:
    messages = row["messages"]
    return messages[1]["content"], messages[2]["content"]


def write_curve(out: Path, name: str, history: list[dict], key: str, title: str, ylim=None) -> None:
    """``name``.jsonl with the history and ``name``.png with ``key`` per step and its running mean."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(out / f"{name}.jsonl", "w") as handle:
        for row in history:
            handle.write(json.dumps(row) + "\n")
    steps = [h["step"] for h in history]
    values = [h[key] for h in history]
    figure, axis = plt.subplots(figsize=(6, 3.5))
    axis.plot(steps, values, lw=0.8, alpha=0.5, label=f"{key} per step")
    window = 10
    if len(values) >= window:
        smooth = [sum(values[i - window:i]) / window for i in range(window, len(values) + 1)]
        axis.plot(steps[window - 1:], smooth, lw=1.5, label=f"mean of {window}")
    axis.set_xlabel("step")
    axis.set_ylabel(key)
    if ylim:
        axis.set_ylim(*ylim)
    axis.set_title(title)
    axis.legend()
    figure.tight_layout()
    figure.savefig(out / f"{name}.png", dpi=110)
    plt.close(figure)
