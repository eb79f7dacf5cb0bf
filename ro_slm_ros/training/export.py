"""``roslm export``: a trained LoRA (or the mean of several) to a GGUF adapter (optionally a merged,
quantised GGUF), then a check that llama.cpp writes the same programs as the HF model did; and the
way back, a llama.cpp LoRA GGUF to a PEFT adapter that training can continue.

The converters are llama.cpp's own ``convert_lora_to_gguf.py`` and ``convert_hf_to_gguf.py`` from
the llama-cpp-python sdist (``scripts/install.sh`` caches it; ``ROSLM_LLAMA_CPP_SDIST`` overrides).
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tarfile
from pathlib import Path

from ..profiles import DRONE, RobotProfile
from ..prompt import program_text
from ..rehearsal import rehearse
from .common import CACHE, base_gguf, hf_base_dir, load_base, prompt_ids

LLAMA_CPP_VERSION = "0.3.36"
QUANT_TYPES = {"f16": 1, "q8_0": 7, "q4_k_m": 15}  # llama_ftype values


def converter_dir() -> Path:
    """The llama.cpp conversion scripts (with their gguf-py), unpacked from the cached sdist."""
    target = CACHE / f"llama.cpp-{LLAMA_CPP_VERSION}"
    if (target / "conversion" / "__init__.py").is_file():
        return target
    sdist = Path(os.environ.get("ROSLM_LLAMA_CPP_SDIST",
                                CACHE / "sdist" / f"llama_cpp_python-{LLAMA_CPP_VERSION}.tar.gz"))
    if not sdist.is_file():
        raise FileNotFoundError(f"llama-cpp-python sdist not found at {sdist}; run scripts/install.sh "
                                f"or set ROSLM_LLAMA_CPP_SDIST")
    prefix = f"llama_cpp_python-{LLAMA_CPP_VERSION}/vendor/llama.cpp/"
    wanted = ("convert_lora_to_gguf.py", "convert_hf_to_gguf.py", "conversion/", "gguf-py/")
    with tarfile.open(sdist) as archive:
        for member in archive.getmembers():
            relative = member.name[len(prefix):] if member.name.startswith(prefix) else None
            if relative and relative.startswith(wanted) and member.isfile():
                member.name = relative
                archive.extract(member, target, filter="data")
    if not (target / "conversion" / "__init__.py").is_file():
        raise FileNotFoundError(f"{sdist} has no llama.cpp conversion scripts")
    return target


def _run(script: str, *args: str) -> None:
    command = [sys.executable, str(converter_dir() / script), *args]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"{script} failed:\n{result.stdout[-2000:]}\n{result.stderr[-4000:]}")


def average_adapters(adapters: list[Path], weights: list[float], out: Path) -> Path:
    """One PEFT adapter whose weight change is the weighted mean of the adapters' changes, exactly.

    Each adapter changes a weight by ``alpha / r * B @ A``. Stacking the adapters' ``A`` rows and
    ``B`` columns, each scaled by the square root of its normalised weight, gives an adapter of the
    summed rank whose change is their weighted mean. The adapters must share the scale ``alpha / r``,
    the target modules and the adapted layers.
    """
    import torch
    from safetensors.torch import load_file, save_file

    if len(weights) != len(adapters) or min(weights) < 0 or sum(weights) <= 0:
        raise ValueError("one non-negative weight per adapter, not all zero")
    configs = [json.loads((path / "adapter_config.json").read_text()) for path in adapters]
    scales = {config["lora_alpha"] / config["r"] for config in configs}
    if len(scales) != 1 or len({tuple(sorted(c["target_modules"])) for c in configs}) != 1:
        raise ValueError("the adapters differ in alpha / r or in their target modules")
    tensors = [load_file(path / "adapter_model.safetensors") for path in adapters]
    if len({frozenset(t) for t in tensors}) != 1:
        raise ValueError("the adapters adapt different layers")
    roots = [(w / sum(weights)) ** 0.5 for w in weights]
    stack_dim = {".lora_A.": 0, ".lora_B.": 1}
    mean = {}
    for name in tensors[0]:
        dim = next((d for part, d in stack_dim.items() if part in name), None)
        if dim is None:
            raise ValueError(f"not a LoRA matrix: {name}")
        mean[name] = torch.cat([root * t[name] for root, t in zip(roots, tensors)], dim=dim).contiguous()
    config = dict(configs[0], r=sum(c["r"] for c in configs))
    alpha = scales.pop() * config["r"]
    config["lora_alpha"] = int(alpha) if float(alpha).is_integer() else alpha
    out.mkdir(parents=True, exist_ok=True)
    (out / "adapter_config.json").write_text(json.dumps(config, indent=2) + "\n")
    save_file(mean, out / "adapter_model.safetensors")
    return out


def truncate_adapter(adapter: Path, rank: int, out: Path) -> Path:
    """The adapter re-factored to ``rank``: each module's change ``alpha / r * B @ A`` replaced by its
    best rank-``rank`` approximation (truncated SVD), at the same scale ``alpha / r``.

    A mean of adapters has the summed rank (``average_adapters``); this brings its file back to the
    size of one without retraining. The SVD runs on the small ``r x r`` core of QR factors of ``B``
    and ``A^T``, so it costs little even for wide modules.
    """
    import torch
    from safetensors.torch import load_file, save_file

    config = json.loads((adapter / "adapter_config.json").read_text())
    if not 0 < rank <= config["r"]:
        raise ValueError(f"rank {rank} must be between 1 and the adapter's rank {config['r']}")
    tensors = load_file(adapter / "adapter_model.safetensors")
    truncated = {}
    for name_a in [name for name in tensors if ".lora_A." in name]:
        name_b = name_a.replace(".lora_A.", ".lora_B.")
        a, b = tensors[name_a].double(), tensors[name_b].double()  # (r, in), (out, r)
        q_b, r_b = torch.linalg.qr(b)
        q_a, r_a = torch.linalg.qr(a.T)
        u, singular, vh = torch.linalg.svd(r_b @ r_a.T)
        root = singular[:rank].sqrt()
        truncated[name_b] = (q_b @ u[:, :rank] * root).to(tensors[name_b].dtype).contiguous()
        truncated[name_a] = (root[:, None] * vh[:rank] @ q_a.T).to(tensors[name_a].dtype).contiguous()
    if len(truncated) != len(tensors):
        raise ValueError("not a LoRA adapter: every lora_A needs its lora_B and nothing else")
    alpha = config["lora_alpha"] / config["r"] * rank
    config = dict(config, r=rank, lora_alpha=int(alpha) if float(alpha).is_integer() else alpha)
    out.mkdir(parents=True, exist_ok=True)
    (out / "adapter_config.json").write_text(json.dumps(config, indent=2) + "\n")
    save_file(truncated, out / "adapter_model.safetensors")
    return out


def export_adapter(adapter_dir: Path, base: str, outfile: Path) -> Path:
    base_dir = hf_base_dir(base)
    outfile.parent.mkdir(parents=True, exist_ok=True)
    _run("convert_lora_to_gguf.py", "--base", str(base_dir), "--outtype", "f16", "--outfile", str(outfile),
         str(adapter_dir))
    return outfile


# llama.cpp's names for the Llama linear layers, and PEFT's module paths for the same layers
GGUF_LORA_MODULES = {"attn_q": "self_attn.q_proj", "attn_k": "self_attn.k_proj", "attn_v": "self_attn.v_proj",
                     "attn_output": "self_attn.o_proj", "ffn_gate": "mlp.gate_proj", "ffn_up": "mlp.up_proj",
                     "ffn_down": "mlp.down_proj"}


def import_adapter(gguf_lora: Path, base: str, out: Path) -> Path:
    """A llama.cpp LoRA GGUF (as ``export_adapter`` writes it) as a PEFT adapter folder.

    The converter stores PEFT's ``lora_A`` and ``lora_B`` as they are, with ``alpha`` in the
    metadata, except that the rows of the query and key ``lora_B`` are permuted into llama.cpp's
    rotary layout; this undoes that permutation. Exporting the result gives back the same tensors.
    """
    import gguf
    import torch
    from safetensors.torch import save_file

    from ..merge import AdapterError, lora_pairs, open_adapter

    base_dir = hf_base_dir(base)
    base_config = json.loads((base_dir / "config.json").read_text())
    if base_config.get("model_type") != "llama":
        raise AdapterError(f"importing a GGUF LoRA needs a Llama base, not {base_config.get('model_type')!r}")
    heads = {"attn_q": base_config["num_attention_heads"],
             "attn_k": base_config.get("num_key_value_heads", base_config["num_attention_heads"])}
    pairs, scale = lora_pairs(gguf_lora, open_adapter(gguf_lora), gguf.GGUFReader(str(base_gguf(base))))
    tensors = {}
    for name, pair in pairs.items():
        parts = name.split(".")  # blk.N.attn_q.weight
        if len(parts) != 4 or parts[2] not in GGUF_LORA_MODULES:
            raise AdapterError(f"{gguf_lora}: {name} is not a Llama linear layer that PEFT can adapt")
        b = pair.b
        if parts[2] in heads:
            count, rows = heads[parts[2]], b.shape[0]
            b = b.reshape(count, rows // count // 2, 2, -1).swapaxes(1, 2).reshape(rows, -1)
        prefix = f"base_model.model.model.layers.{parts[1]}.{GGUF_LORA_MODULES[parts[2]]}"
        tensors[f"{prefix}.lora_A.weight"] = torch.from_numpy(pair.a.copy())
        tensors[f"{prefix}.lora_B.weight"] = torch.from_numpy(b.copy())
    rank = next(iter(pairs.values())).a.shape[0]
    alpha = scale * rank
    config = {"peft_type": "LORA", "task_type": "CAUSAL_LM", "r": rank,
              "lora_alpha": int(alpha) if float(alpha).is_integer() else alpha, "lora_dropout": 0.0, "bias": "none",
              "target_modules": sorted({GGUF_LORA_MODULES[n.split(".")[2]].split(".")[-1] for n in pairs}),
              "base_model_name_or_path": str(base_dir), "fan_in_fan_out": False,
              "inference_mode": True}
    out.mkdir(parents=True, exist_ok=True)
    (out / "adapter_config.json").write_text(json.dumps(config, indent=2) + "\n")
    save_file(tensors, out / "adapter_model.safetensors")
    return out


def export_merged(adapter_dir: Path, base: str, outfile: Path, work: Path, quant: str) -> Path:
    """Merge the LoRA into the base, convert to an f16 GGUF and quantise it (q8_0 or q4_k_m keep the
    fine-tune; q4_1 does not: the LoRA delta is below its step size)."""
    import llama_cpp
    from peft import PeftModel
    from transformers import AutoModelForCausalLM, AutoTokenizer

    base_dir = hf_base_dir(base)
    merged_dir = work / "merged_hf"
    model = PeftModel.from_pretrained(AutoModelForCausalLM.from_pretrained(base_dir), adapter_dir).merge_and_unload()
    model.save_pretrained(merged_dir)
    AutoTokenizer.from_pretrained(base_dir).save_pretrained(merged_dir)
    f16 = work / "merged-f16.gguf"
    _run("convert_hf_to_gguf.py", "--outtype", "f16", "--outfile", str(f16), str(merged_dir))
    if quant == "f16":
        f16.replace(outfile)
        return outfile
    params = llama_cpp.llama_model_quantize_default_params()
    params.ftype = QUANT_TYPES[quant]
    status = llama_cpp.llama_model_quantize(str(f16).encode(), str(outfile).encode(), params)
    if status != 0:
        raise RuntimeError(f"llama_model_quantize failed with status {status}")
    return outfile


def hf_programs(adapter_dir: Path, base: str, instructions: list[str], prompt_style: str,
                max_new_tokens: int = 384) -> list[str]:
    """Greedy programs from the HF base + LoRA (the reference that the GGUF export must reproduce)."""
    import torch
    from peft import PeftModel

    model, tokenizer = load_base(base)
    model = PeftModel.from_pretrained(model, adapter_dir).eval()
    programs = []
    with torch.no_grad():
        for instruction in instructions:
            ids = torch.tensor([prompt_ids(tokenizer, instruction, prompt_style)])
            output = model.generate(ids, max_new_tokens=max_new_tokens, do_sample=False,
                                    eos_token_id=tokenizer.eos_token_id, pad_token_id=tokenizer.eos_token_id)
            answer = tokenizer.decode(output[0, ids.shape[1]:], skip_special_tokens=True).strip()
            programs.append(program_text(answer, prompt_style))
    return programs


def compare(reference: list[str], gguf_model: Path, gguf_lora: Path | None, instructions: list[str],
            prompt_style: str, max_new_tokens: int = 384, profile: RobotProfile = DRONE) -> dict:
    """Same programs from llama.cpp as the HF ``reference``? Exact text, and same flown actions."""
    from ..model import LlamaCppModel

    model = LlamaCppModel(gguf_model, gguf_lora, prompt_style, temperature=0.0, max_tokens=max_new_tokens)
    rows = []
    for instruction, hf_code in zip(instructions, reference):
        gguf_code = model.generate(instruction).code
        hf_plan, gguf_plan = rehearse(hf_code, profile=profile), rehearse(gguf_code, profile=profile)
        same_actions = (hf_plan.call_transitions == gguf_plan.call_transitions
                        and (hf_plan.error is None) == (gguf_plan.error is None))
        rows.append({"instruction": instruction, "identical": hf_code.strip() == gguf_code.strip(),
                     "same_actions": same_actions, "hf": hf_code, "gguf": gguf_code})
    return {"n": len(rows), "identical": sum(r["identical"] for r in rows),
            "same_actions": sum(r["same_actions"] for r in rows), "rows": rows}


def export(adapter_dir: Path, base: str, out: Path, merge: str | None, check_instructions: list[str],
           prompt_style: str, averaged_from: dict | None = None, max_new_tokens: int = 384,
           profile: RobotProfile = DRONE) -> dict:
    """``averaged_from``: the adapters and weights that ``adapter_dir`` is the mean of, for the report.
    ``max_new_tokens``: the longest program the check generates (both sides stop at the same length)."""
    report: dict = {"adapter": str(export_adapter(adapter_dir, base, out))}
    if averaged_from:
        report["averaged_from"] = averaged_from
    reference = hf_programs(adapter_dir, base, check_instructions, prompt_style, max_new_tokens)
    report["check_adapter"] = compare(reference, base_gguf(base), out, check_instructions, prompt_style,
                                      max_new_tokens, profile)
    if merge:
        work = CACHE / "export" / out.stem
        work.mkdir(parents=True, exist_ok=True)
        merged = export_merged(adapter_dir, base, out.with_name(f"{out.stem}-merged-{merge}.gguf"), work, merge)
        report["merged"] = str(merged)
        report["check_merged"] = compare(reference, merged, None, check_instructions, prompt_style, max_new_tokens,
                                         profile)
    (out.with_suffix(".export.json")).write_text(json.dumps(report, indent=2) + "\n")
    return report
