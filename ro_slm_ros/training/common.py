"""What SFT, GRPO, the recipe and export share: configs, the base model, the chat encoding, run files.

Configs are dataclasses whose fields carry their help text. A run's settings are the dataclass
defaults, then the YAML file, then ``--set KEY=VALUE``; unlike TRL's parser, an unknown key is an
error, so a misspelt setting cannot be silently ignored.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import shutil
import types
import typing
from dataclasses import asdict, fields
from pathlib import Path
from typing import Any, TypeVar

import yaml

from .. import config as params_config
from ..prompt import chat_messages, untemplated_chat_format

T = TypeVar("T")
IGNORE = -100
CACHE = params_config.CACHE
RUN_CONFIG = "roslm_config.json"  # the resolved config, in the run's folder and in each checkpoint


def setting(default: Any, help: str) -> Any:
    """A config field with its help text (a list or dict default is copied per instance)."""
    if isinstance(default, (list, dict)):
        return dataclasses.field(default_factory=lambda: type(default)(default), metadata={"help": help})
    return dataclasses.field(default=default, metadata={"help": help})


# -- configs -------------------------------------------------------------------------------------

def _coerce(name: str, annotation: Any, value: Any) -> Any:
    """``value`` as the field's type: YAML reads ``1e-3`` as a string and ``5`` where a float is meant."""
    kind = typing.get_origin(annotation) or annotation
    if kind in (typing.Union, types.UnionType):
        return value
    try:
        if kind is float and isinstance(value, (int, str)) and not isinstance(value, bool):
            return float(value)
        if kind is int and isinstance(value, str):
            return int(value)
        if kind is str and isinstance(value, (int, float)) and not isinstance(value, bool):
            return str(value)
    except ValueError:
        raise ValueError(f"setting {name}: {value!r} is not a {kind.__name__}") from None
    expected = {float: (float,), int: (int,), bool: (bool,), str: (str,), list: (list, tuple), dict: (dict,)}.get(kind)
    if expected and (not isinstance(value, expected) or (kind is int and isinstance(value, bool))):
        raise ValueError(f"setting {name}: {value!r} is not a {kind.__name__}")
    return list(value) if kind is list else value


def load_config(cls: type[T], path: Path | None, overrides: dict[str, Any] | None = None) -> T:
    """Defaults, then the YAML file, then ``overrides``; unknown keys and wrong types are errors."""
    raw = (yaml.safe_load(Path(path).read_text()) if path else None) or {}
    if not isinstance(raw, dict):
        raise ValueError(f"{path}: a config file is a mapping of setting: value")
    raw.update(overrides or {})
    hints = typing.get_type_hints(cls)
    known = {f.name for f in fields(cls)}
    raw = {key: _coerce(key, hints[key], value) if key in known else value for key, value in raw.items()}
    return params_config.settings_dataclass(cls, raw, cls.__name__)


def parse_overrides(items: list[str] | None) -> dict[str, Any]:
    """``KEY=VALUE`` strings (values in YAML: ``[a, b]``, ``true``, ``0.5``) to a dict."""
    overrides = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ValueError(f"--set wants KEY=VALUE, got {item!r}")
        overrides[key.strip()] = yaml.safe_load(value)
    return overrides


def config_help(config) -> str:
    """The resolved config as YAML, each setting preceded by its help text."""
    lines = [f"# {type(config).__name__}: defaults, then the YAML file, then --set KEY=VALUE"]
    for f in fields(config):
        lines.append(f"# {f.metadata.get('help', '')}")
        lines.append(f"{f.name}: {json.dumps(getattr(config, f.name))}")  # JSON values are YAML too
    return "\n".join(lines) + "\n"


def config_digest(config) -> str:
    """A short hash of the resolved config: a finished run is reused only for the same settings."""
    return hashlib.sha256(json.dumps(asdict(config), sort_keys=True).encode()).hexdigest()[:16]


def save_config(config, folder: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    payload = {"config": asdict(config), "kind": type(config).__name__, "digest": config_digest(config)}
    (folder / RUN_CONFIG).write_text(json.dumps(payload, indent=2) + "\n")


# -- the base model ------------------------------------------------------------------------------

def is_hf_base(base: str) -> bool:
    """An HF checkpoint folder or hub id (a larger base on GPUs), rather than a GGUF file."""
    return bool(base) and not base.startswith("pip:") and not base.endswith(".gguf")


def base_gguf(base: str) -> Path:
    """A GGUF path or ``pip:<package>/<file>``; empty means the shipped default base."""
    if not base:
        return params_config.model_choice(params_config.load_params(None)).path
    if is_hf_base(base):
        raise ValueError(f"{base!r} is an HF checkpoint, not a GGUF base: export and the llama.cpp check want "
                         f"the GGUF that the model runs on")
    return params_config.resolve_model_file(base)


def gguf_to_hf(gguf: Path, out: Path) -> Path:
    """The GGUF base, dequantised by transformers, saved once as a plain HF checkpoint under ``out``.

    Reading a GGUF (and converting its tokenizer) takes minutes on this CPU; the saved checkpoint
    loads in seconds, is what the trainers and the llama.cpp converters' ``--base`` read, and keeps
    the GGUF quantiser's marks off the model. Written to a temporary folder and renamed, so that
    concurrent runs never read half a checkpoint.
    """
    import torch
    from transformers import AutoModelForCausalLM, AutoTokenizer

    if (out / "config.json").is_file():
        return out
    tokenizer = AutoTokenizer.from_pretrained(gguf.parent, gguf_file=gguf.name)
    if not tokenizer.chat_template:
        from gguf import GGUFReader
        architecture = GGUFReader(gguf).get_field("general.architecture").contents()
        tokenizer.chat_template = untemplated_chat_format(architecture, gguf)
    loaded = AutoModelForCausalLM.from_pretrained(gguf.parent, gguf_file=gguf.name, dtype=torch.float32)
    model_config = loaded.config
    if hasattr(model_config, "quantization_config"):
        del model_config.quantization_config  # GGUF-loaded models refuse save_pretrained otherwise
    plain = AutoModelForCausalLM.from_config(model_config)
    plain.load_state_dict(loaded.state_dict())
    plain.tie_weights()
    partial = out.with_name(f"{out.name}.partial-{os.getpid()}")
    shutil.rmtree(partial, ignore_errors=True)
    plain.save_pretrained(partial)
    tokenizer.save_pretrained(partial)
    try:
        partial.rename(out)
    except OSError:  # another process got there first
        shutil.rmtree(partial, ignore_errors=True)
    return out


def hf_base_dir(base: str) -> Path:
    """The base as an HF checkpoint folder: the GGUF's cached conversion, or the folder itself."""
    if is_hf_base(base):
        return Path(base)
    gguf = base_gguf(base)
    return gguf_to_hf(gguf, CACHE / "hf" / gguf.stem)


def load_base(base: str, dtype=None):
    """The base model in fp32 (bf16 is autocast in training) and its tokenizer.

    ``base``: empty (the shipped GGUF base), a GGUF path, ``pip:<package>/<file>``, or an HF
    checkpoint folder or hub id for a larger base.
    """
    import torch
    from transformers import AutoModelForCausalLM, AutoTokenizer

    source = str(hf_base_dir(base))
    tokenizer = AutoTokenizer.from_pretrained(source)
    model = AutoModelForCausalLM.from_pretrained(source, dtype=dtype or torch.float32)
    if tokenizer.pad_token is None:
        tokenizer.pad_token = tokenizer.eos_token
    return model, tokenizer


# -- the chat encoding ---------------------------------------------------------------------------

def prompt_ids(tokenizer, instruction: str, prompt_style: str) -> list[int]:
    """Token ids of the chat prompt up to the assistant turn, as the gguf source renders it."""
    return tokenizer(prompt_text(tokenizer, instruction, prompt_style), add_special_tokens=False)["input_ids"]


def prompt_text(tokenizer, instruction: str, prompt_style: str) -> str:
    return tokenizer.apply_chat_template(chat_messages(instruction, prompt_style), tokenize=False,
                                         add_generation_prompt=True)


def encode_pair(tokenizer, instruction: str, code: str, prompt_style: str, max_length: int) -> dict | None:
    """input_ids with labels on the assistant answer (and its end-of-turn token) only.

    Tokenised here rather than by TRL, so that training sees exactly the prompt tokens that
    llama.cpp sees at inference (prompt and answer are tokenised apart, as they are generated).
    """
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


# -- runs: threads, checkpoints, curves ----------------------------------------------------------

def on_cpu() -> bool:
    import torch

    return not torch.cuda.is_available()


def use_bf16(precision: str) -> bool:
    """Whether to autocast to bf16. On a CPU without AVX512-BF16 or AMX (this AVX2 machine), bf16
    matmuls are emulated at about 1/100 of the fp32 speed: one SFT step took minutes, not seconds."""
    import torch

    if precision not in ("auto", "bf16", "fp32"):
        raise ValueError(f"precision {precision!r}: use auto, bf16 or fp32")
    if precision != "auto":
        return precision == "bf16"
    if torch.cuda.is_available():
        return torch.cuda.is_bf16_supported()
    return bool(torch.cpu._is_avx512_bf16_supported() or torch.cpu._is_amx_tile_supported())


def set_threads(threads: int) -> None:
    """CPU threads for torch; on GPUs the data loader and accelerate decide."""
    import torch

    if on_cpu() and threads > 0:
        torch.set_num_threads(threads)


def last_checkpoint(folder: Path) -> Path | None:
    """The newest complete ``checkpoint-N`` under ``folder`` (the one a rerun resumes from)."""
    if not folder.is_dir():
        return None
    done = [p for p in folder.glob("checkpoint-*") if (p / "trainer_state.json").is_file()
            and p.name.split("-")[-1].isdigit()]
    return max(done, key=lambda p: int(p.name.split("-")[-1]), default=None)


def run_files_callback(config, out: Path, curve: str, key: str, title: str, ylim=None):
    """A trainer callback: the resolved config into each checkpoint, the curve redrawn at each save."""
    from transformers import TrainerCallback

    class RunFiles(TrainerCallback):
        def on_save(self, args, state, control, **kwargs):
            if state.is_world_process_zero:
                save_config(config, Path(args.output_dir) / f"checkpoint-{state.global_step}")
                write_curve(out, curve, step_history(state.log_history), key, title, ylim)

    return RunFiles()


def step_history(log_history: list[dict]) -> list[dict]:
    """The trainer's per-step log rows (not the end-of-training summary or the validation-loss rows)."""
    return [row for row in log_history if "step" in row and ("loss" in row or "reward" in row)]


def write_curve(out: Path, name: str, history: list[dict], key: str, title: str, ylim=None) -> None:
    """``name``.jsonl with the history and ``name``.png with ``key`` per step and its running mean."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    with open(out / f"{name}.jsonl", "w") as handle:
        for row in history:
            handle.write(json.dumps(row) + "\n")
    rows = [h for h in history if key in h]
    steps = [h["step"] for h in rows]
    values = [h[key] for h in rows]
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
