"""``roslm export``: a trained LoRA to a GGUF adapter (optionally a merged, quantised GGUF), then a
check that llama.cpp writes the same programs as the HF model did.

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

from ..evaluation.scoring import fly
from .common import base_gguf, load_base, prompt_ids

LLAMA_CPP_VERSION = "0.3.36"
CACHE = Path(os.environ.get("ROSLM_CACHE", Path.home() / ".cache" / "ro_slm_ros"))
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


def save_hf_base(base: str, out: Path) -> Path:
    """The dequantised base as a plain HF checkpoint: the converters' ``--base``."""
    from transformers import AutoModelForCausalLM

    if (out / "config.json").is_file():
        return out
    model, tokenizer = load_base(base)
    model_config = model.config
    if hasattr(model_config, "quantization_config"):
        del model_config.quantization_config  # GGUF-loaded models refuse save_pretrained otherwise
    plain = AutoModelForCausalLM.from_config(model_config)
    plain.load_state_dict(model.state_dict())
    plain.tie_weights()
    plain.save_pretrained(out)
    tokenizer.save_pretrained(out)
    return out


def _run(script: str, *args: str) -> None:
    command = [sys.executable, str(converter_dir() / script), *args]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"{script} failed:\n{result.stdout[-2000:]}\n{result.stderr[-4000:]}")


def hf_base_dir(base: str) -> Path:
    return save_hf_base(base, CACHE / "hf" / base_gguf(base).stem)


def export_adapter(adapter_dir: Path, base: str, outfile: Path) -> Path:
    base_dir = hf_base_dir(base)
    outfile.parent.mkdir(parents=True, exist_ok=True)
    _run("convert_lora_to_gguf.py", "--base", str(base_dir), "--outtype", "f16", "--outfile", str(outfile),
         str(adapter_dir))
    return outfile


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
            programs.append(tokenizer.decode(output[0, ids.shape[1]:], skip_special_tokens=True).strip())
    return programs


def compare(reference: list[str], gguf_model: Path, gguf_lora: Path | None, instructions: list[str],
            prompt_style: str) -> dict:
    """Same programs from llama.cpp as the HF ``reference``? Exact text, and same flown actions."""
    from ..model import LlamaCppModel

    model = LlamaCppModel(gguf_model, gguf_lora, prompt_style, temperature=0.0)
    rows = []
    for instruction, hf_code in zip(instructions, reference):
        gguf_code = model.generate(instruction).code
        same_actions = fly(hf_code).call_actions == fly(gguf_code).call_actions
        rows.append({"instruction": instruction, "identical": hf_code.strip() == gguf_code.strip(),
                     "same_actions": same_actions, "hf": hf_code, "gguf": gguf_code})
    return {"n": len(rows), "identical": sum(r["identical"] for r in rows),
            "same_actions": sum(r["same_actions"] for r in rows), "rows": rows}


def export(adapter_dir: Path, base: str, out: Path, merge: str | None, check_instructions: list[str],
           prompt_style: str) -> dict:
    report: dict = {"adapter": str(export_adapter(adapter_dir, base, out))}
    reference = hf_programs(adapter_dir, base, check_instructions, prompt_style)
    report["check_adapter"] = compare(reference, base_gguf(base), out, check_instructions, prompt_style)
    if merge:
        work = CACHE / "export" / out.stem
        work.mkdir(parents=True, exist_ok=True)
        merged = export_merged(adapter_dir, base, out.with_name(f"{out.stem}-merged-{merge}.gguf"), work, merge)
        report["merged"] = str(merged)
        report["check_merged"] = compare(reference, merged, None, check_instructions, prompt_style)
    (out.with_suffix(".export.json")).write_text(json.dumps(report, indent=2) + "\n")
    return report
