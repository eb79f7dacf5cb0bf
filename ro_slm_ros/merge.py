"""A GGUF base with a llama.cpp LoRA adapter merged into it, built with numpy and gguf-py (no torch),
cached, so that the node runs one model with no adapter applied at run time.

Each adapted weight becomes ``dequantize(W) + alpha / rank * B @ A``, quantised to Q8_0 (the node's
type); every other tensor and every metadata key is copied unchanged (``general.file_type`` names the
type). A 4-bit type would erase the fine-tune: the adapter's change is smaller than its quantisation
step. The 5-bit types in ``MERGE_TYPES`` are smaller files that keep less of it, for measuring
(docs/results.md, "The merged weights' type"). The merged file lives under ``<cache>/merged/``, named by its type
and a hash of the base's and the adapter's bytes, and is written to a temporary file and renamed, so
that an interrupted build leaves no file that looks finished.

    python -m ro_slm_ros.merge [--base GGUF --lora GGUF] [--type q8_0]   # default: every pair models/default.yaml ships
"""
from __future__ import annotations

import argparse
import hashlib
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from . import config

# Part of the cache key: a change to how the merge is computed must not reuse older files.
MERGE_FORMAT = 1
QUANT = "q8_0"  # the node's
MERGE_TYPES = ("q8_0", "q5_1", "q5_0")  # 32-wide blocks, which SmolLM2's 576-wide rows take; K-quants do not
LORA_SUFFIXES = (".lora_a", ".lora_b")


class AdapterError(ValueError):
    """The adapter file cannot be merged into the base."""


@dataclass(frozen=True)
class LoraPair:
    a: np.ndarray  # (rank, in), float32
    b: np.ndarray  # (out, rank), float32


def merged_path(base: Path, adapter: Path, cache: Path | None = None, quant: str = QUANT) -> Path:
    """Where the merge of ``adapter`` into ``base`` as ``quant`` is cached (the file may not exist yet)."""
    _check_merge_type(quant)  # before hashing, which takes seconds
    digest = hashlib.sha256(f"merge {MERGE_FORMAT} {quant}\n".encode())
    for path in (base, adapter):
        with open(path, "rb") as source:
            while chunk := source.read(1 << 20):
                digest.update(chunk)
            digest.update(b"\0end of file\0")
    stem = Path(adapter).name.removesuffix(".gguf").removesuffix(".lora")
    return (cache or config.CACHE) / "merged" / f"{stem}-{quant}-{digest.hexdigest()[:16]}.gguf"


def ensure_merged(base: Path, adapter: Path, cache: Path | None = None,
                  log: Callable[[str], object] | None = None, quant: str = QUANT) -> Path:
    """The cached merge of ``adapter`` into ``base`` as ``quant``, built first when the cache lacks it.
    ``log(message)`` hears about a build."""
    target = merged_path(base, adapter, cache, quant)
    if not target.is_file():
        if log:
            log(f"merging {Path(adapter).name} into {Path(base).name} ({quant}) -> {target}")
        merge(base, adapter, target, quant)
    return target


def open_adapter(adapter: Path):
    """A ``GGUFReader`` of ``adapter``, once it is known to be a llama.cpp LoRA adapter."""
    import gguf

    try:
        reader = gguf.GGUFReader(str(adapter))
    except (ValueError, OSError) as err:
        raise AdapterError(f"{adapter} is not a readable GGUF file: {err}") from None
    kind = _string(reader, "general.type"), _string(reader, "adapter.type")
    if kind != ("adapter", "lora") or "adapter.lora.alpha" not in reader.fields:
        raise AdapterError(f"{adapter} is not a llama.cpp LoRA adapter (general.type, adapter.type = {kind}, "
                           f"adapter.lora.alpha {'present' if 'adapter.lora.alpha' in reader.fields else 'missing'})")
    return reader


def lora_pairs(adapter: Path, reader, base_reader) -> tuple[dict[str, LoraPair], float]:
    """The adapter's (``reader``'s) A and B per base tensor name, checked against the base, and its scale."""
    if _string(reader, "general.architecture") != _string(base_reader, "general.architecture"):
        raise AdapterError(f"{adapter} is for architecture {_string(reader, 'general.architecture')!r}, "
                           f"the base is {_string(base_reader, 'general.architecture')!r}")
    base_shapes = {t.name: _numpy_shape(t) for t in base_reader.tensors}
    halves: dict[str, dict[str, np.ndarray]] = {}
    for tensor in reader.tensors:
        target, suffix = tensor.name[:-len(".lora_a")], tensor.name[-len(".lora_a"):]
        if suffix not in LORA_SUFFIXES or target not in base_shapes:
            raise AdapterError(f"{adapter}: tensor {tensor.name} is not the lora_a or lora_b of a base tensor")
        halves.setdefault(target, {})[suffix] = _dequantize(tensor)
    pairs, ranks = {}, set()
    for target, half in halves.items():
        if len(half) != 2:
            raise AdapterError(f"{adapter}: {target} has only {', '.join(half)}")
        a, b = half[".lora_a"], half[".lora_b"]
        if a.ndim != 2 or b.ndim != 2 or (b.shape[0], a.shape[1]) != base_shapes[target] or a.shape[0] != b.shape[1]:
            raise AdapterError(f"{adapter}: {target} has lora_a {a.shape} and lora_b {b.shape} (numpy order), "
                               f"which do not make the base's {base_shapes[target]}")
        pairs[target] = LoraPair(a, b)
        ranks.add(a.shape[0])
    if not pairs:
        raise AdapterError(f"{adapter} has no LoRA tensors")
    if len(ranks) != 1:
        raise AdapterError(f"{adapter} mixes LoRA ranks {sorted(ranks)}")
    # llama.cpp applies alpha / rank, the rank being lora_a's row count (ggml's ne[1])
    return pairs, float(reader.fields["adapter.lora.alpha"].contents()) / ranks.pop()


def merge(base: Path, adapter: Path, out: Path, quant: str = QUANT) -> Path:
    """Write the merge of ``adapter`` into ``base`` at ``out`` as ``quant`` (one of ``MERGE_TYPES``), atomically."""
    import gguf

    _check_merge_type(quant)
    adapter_reader = open_adapter(adapter)  # first: reading the base takes seconds
    reader = gguf.GGUFReader(str(base))
    pairs, scale = lora_pairs(adapter, adapter_reader, reader)
    file_type = gguf.LlamaFileType[f"MOSTLY_{quant.upper()}"]
    tensor_type = gguf.GGMLQuantizationType[quant.upper()]
    out.parent.mkdir(parents=True, exist_ok=True)
    descriptor, temporary = tempfile.mkstemp(dir=out.parent, prefix=out.name + ".", suffix=".part")
    os.close(descriptor)
    os.chmod(temporary, 0o644)  # mkstemp's 0600 would hide a shared cache from other users
    try:
        writer = gguf.GGUFWriter(temporary, _string(reader, "general.architecture"))
        for field in reader.fields.values():
            if field.name.startswith("GGUF.") or field.name == "general.architecture":
                continue
            if field.name == "general.file_type":
                writer.add_file_type(file_type)
            elif field.name == "general.alignment":  # the writer pads the tensor data to it
                writer.add_custom_alignment(int(field.contents()))
            else:
                array = field.types[0] == gguf.GGUFValueType.ARRAY
                writer.add_key_value(field.name, field.contents(), field.types[0],
                                     sub_type=field.types[-1] if array else None)
        if "general.file_type" not in reader.fields:
            writer.add_file_type(file_type)
        for tensor in reader.tensors:
            if tensor.name in pairs:
                shape = _numpy_shape(tensor)
                block, size = gguf.GGML_QUANT_SIZES[tensor_type]
                writer.add_tensor_info(tensor.name, shape, np.dtype(np.float32),
                                       shape[0] * shape[1] // block * size, raw_dtype=tensor_type)
            else:
                writer.add_tensor_info(tensor.name, tensor.data.shape, tensor.data.dtype, tensor.data.nbytes,
                                       raw_dtype=tensor.tensor_type)
        writer.write_header_to_file()
        writer.write_kv_data_to_file()
        writer.write_ti_data_to_file()
        for tensor in reader.tensors:
            pair = pairs.get(tensor.name)
            if pair is None:
                writer.write_tensor_data(tensor.data)
            else:
                weight = _dequantize(tensor) + scale * (pair.b @ pair.a)
                writer.write_tensor_data(gguf.quants.quantize(weight, tensor_type))
        writer.close()
        os.replace(temporary, out)
    finally:
        if os.path.exists(temporary):
            os.unlink(temporary)
    return out


def _check_merge_type(quant: str) -> None:
    if quant not in MERGE_TYPES:
        raise ValueError(f"merge type {quant!r}: use one of {', '.join(MERGE_TYPES)}")


def _numpy_shape(tensor) -> tuple[int, ...]:
    """GGUF lists dimensions fastest first; numpy, slowest first."""
    return tuple(int(n) for n in reversed(tensor.shape.tolist()))


def _dequantize(tensor) -> np.ndarray:
    import gguf

    return gguf.quants.dequantize(tensor.data, tensor.tensor_type).reshape(_numpy_shape(tensor)).astype(np.float32)


def _string(reader, key: str) -> str | None:
    field = reader.fields.get(key)
    return field.contents() if field is not None else None


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m ro_slm_ros.merge", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--base", help="base GGUF (path or pip:<package>/<file>; default: models/default.yaml's)")
    parser.add_argument("--lora", help="GGUF LoRA adapter (default: models/default.yaml's)")
    parser.add_argument("--type", choices=MERGE_TYPES, default=QUANT,
                        help=f"quantisation of the adapted weights (default {QUANT}, the one the node loads)")
    args = parser.parse_args(argv)
    if args.base or args.lora:
        shipped = config.model_choice(config.DEFAULTS)
        pairs = [(config.resolve_model_file(args.base) if args.base else shipped.path,
                  config.resolve_model_file(args.lora) if args.lora else shipped.lora_path)]
    else:  # every robot profile's shipped pair
        pairs = [(config.resolve_model_file(entry["base"]), config.resolve_model_file(entry["lora"]))
                 for entry in config.shipped_models().values() if entry.get("lora")]
    if not pairs or any(adapter is None for _, adapter in pairs):
        parser.error("no adapter: models/default.yaml names none and --lora is not given")
    for base, adapter in pairs:
        try:
            path = ensure_merged(base, adapter, log=print, quant=args.type)
        except (AdapterError, FileNotFoundError) as err:
            print(f"error: {err}")
            return 1
        print(f"merged model: {path} ({path.stat().st_size / 1e6:.0f} MB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
