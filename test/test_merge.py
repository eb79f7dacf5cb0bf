"""The merged model (ro_slm_ros/merge.py) against the shipped base + adapter, on the real GGUFs."""
import json

import gguf
import numpy as np
import pytest

from ro_slm_ros import config, merge
from ro_slm_ros.model import LlamaCppModel
from ro_slm_ros.rehearsal import rehearse

# One instruction from each of seven dev-suite categories.
SAMPLE_IDS = ("dev-single-001", "dev-sequence-026", "dev-repetition-056", "dev-return-081", "dev-frames-131",
              "dev-heading-155", "dev-square-205")
SHIPPED = config.model_choice(config.DEFAULTS)


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("cache")


@pytest.fixture(scope="module")
def merged(cache):
    messages = []
    path = merge.ensure_merged(SHIPPED.path, SHIPPED.lora_path, cache, log=messages.append)
    assert len(messages) == 1 and "merging" in messages[0]
    return path


def test_the_merge_is_reused_from_the_cache(merged, cache, monkeypatch):
    def rebuild(*args):
        raise AssertionError("rebuilt a merge that the cache holds")

    monkeypatch.setattr(merge, "merge", rebuild)
    messages = []
    assert merge.ensure_merged(SHIPPED.path, SHIPPED.lora_path, cache, log=messages.append) == merged
    assert messages == []
    assert merged.parent == cache / "merged" and list(merged.parent.iterdir()) == [merged]


@pytest.mark.parametrize("quant", ["q8_0", "q5_0"])
def test_the_merge_changes_only_the_adapted_tensors_and_the_file_type(quant, merged, tmp_path):
    path = merged if quant == merge.QUANT else merge.ensure_merged(SHIPPED.path, SHIPPED.lora_path, tmp_path,
                                                                   quant=quant)
    assert quant in path.name and path != merge.merged_path(SHIPPED.path, SHIPPED.lora_path, tmp_path, "q5_1")
    base, out = gguf.GGUFReader(str(SHIPPED.path)), gguf.GGUFReader(str(path))
    adapted = {t.name.rsplit(".", 1)[0] for t in gguf.GGUFReader(str(SHIPPED.lora_path)).tensors}
    assert [t.name for t in out.tensors] == [t.name for t in base.tensors]
    for before, after in zip(base.tensors, out.tensors):
        assert after.shape.tolist() == before.shape.tolist()
        if before.name in adapted:
            assert after.tensor_type == gguf.GGMLQuantizationType[quant.upper()]
        else:
            assert after.tensor_type == before.tensor_type and np.array_equal(after.data, before.data)
    assert list(out.fields) == list(base.fields)
    for name, field in base.fields.items():
        if name != "general.file_type":
            assert out.fields[name].contents() == field.contents(), name
    assert out.fields["general.file_type"].contents() == gguf.LlamaFileType[f"MOSTLY_{quant.upper()}"]
    # one adapted weight holds W + scale * B @ A, nearer to it than to W alone
    pairs, scale = merge.lora_pairs(SHIPPED.lora_path, merge.open_adapter(SHIPPED.lora_path), base)
    name = "blk.0.attn_q.weight"
    weight = merge._dequantize(next(t for t in base.tensors if t.name == name))
    wanted = weight + scale * (pairs[name].b @ pairs[name].a)
    written = merge._dequantize(next(t for t in out.tensors if t.name == name))
    assert np.abs(written - wanted).mean() < np.abs(written - weight).mean()
    assert LlamaCppModel(path, None, SHIPPED.prompt_style, n_threads=1).generate("Climb 2 m.").completion_tokens > 0


@pytest.mark.parametrize("lookup", [0, 10])
def test_the_generation_tokens_are_the_prompt_then_the_program(merged, lookup):
    """scripts/bench_speed.py replays these tokens; prompt lookup leaves rejected drafts behind them."""
    model = LlamaCppModel(merged, None, SHIPPED.prompt_style, n_threads=1, prompt_lookup_tokens=lookup)
    for instruction in ("Fly 4 m forward, then turn left 90 degrees.", "Fly a 5 m square, then climb 3 m."):
        generation = model.generate(instruction)
        tokens, prompt_length = model.generation_tokens(generation)
        assert prompt_length > 0 and len(tokens) - prompt_length > 5
        assert model._llm.detokenize(tokens[prompt_length:]).decode() == generation.text
        assert instruction in model._llm.detokenize(tokens[:prompt_length]).decode()


def test_the_merged_model_writes_the_programs_of_base_plus_adapter(merged):
    tasks = {row["id"]: row for row in map(json.loads, (config.share_dir() / "suites" / "dev.jsonl").open())}
    with_adapter = LlamaCppModel(SHIPPED.path, SHIPPED.lora_path, SHIPPED.prompt_style, n_threads=1)
    merged_model = LlamaCppModel(merged, None, SHIPPED.prompt_style, n_threads=1)
    rows = []
    for task_id in SAMPLE_IDS:
        instruction = tasks[task_id]["instruction"]
        adapter_code, merged_code = with_adapter.generate(instruction).code, merged_model.generate(instruction).code
        same_flight = rehearse(adapter_code).call_transitions == rehearse(merged_code).call_transitions
        rows.append((task_id, adapter_code == merged_code, same_flight, adapter_code, merged_code))
    identical = sum(row[1] for row in rows)
    print(f"merged vs base + adapter: {identical}/{len(rows)} identical programs, "
          f"{sum(row[2] for row in rows)}/{len(rows)} with the same flown actions")
    assert all(row[2] for row in rows), [row for row in rows if not row[2]]
    # Q8_0 rounding may change a token now and then without changing the flight.
    assert identical >= len(rows) - 1, [row for row in rows if not row[1]]


def test_the_node_parameters_load_the_merge_or_the_adapter(merged, cache, monkeypatch):
    monkeypatch.setattr(config, "CACHE", cache)
    model = LlamaCppModel.from_params(dict(config.DEFAULTS, **{"model.n_threads": 1}))
    assert (model.model_path, model.lora_path) == (merged, None)
    model = LlamaCppModel.from_params(dict(config.DEFAULTS, **{"model.n_threads": 1, "model.merge_adapter": False}))
    assert (model.model_path, model.lora_path) == (SHIPPED.path, SHIPPED.lora_path)


def _adapter(path, tensors):
    writer = gguf.GGUFWriter(str(path), "llama")
    writer.add_string("general.type", "adapter")
    writer.add_string("adapter.type", "lora")
    writer.add_float32("adapter.lora.alpha", 64.0)
    for name, array in tensors.items():
        writer.add_tensor(name, array)
    writer.write_header_to_file()
    writer.write_kv_data_to_file()
    writer.write_tensors_to_file()
    writer.close()
    return path


def test_a_bad_adapter_is_refused_with_the_reason(tmp_path):
    text = tmp_path / "notes.lora.gguf"
    text.write_text("not a model\n")
    with pytest.raises(merge.AdapterError, match="not a readable GGUF file"):
        merge.merge(SHIPPED.path, text, tmp_path / "out.gguf")
    with pytest.raises(merge.AdapterError, match="not a llama.cpp LoRA adapter"):
        merge.merge(SHIPPED.path, SHIPPED.path, tmp_path / "out.gguf")
    with pytest.raises(ValueError, match="merge type 'q4_1'"):  # a 4-bit type would erase the fine-tune
        merge.merge(SHIPPED.path, SHIPPED.lora_path, tmp_path / "out.gguf", "q4_1")
    assert list(tmp_path.iterdir()) == [text]

    base = gguf.GGUFReader(str(SHIPPED.path))
    a, b = np.zeros((8, 576), np.float16), np.zeros((576, 8), np.float16)
    for number, (tensors, reason) in enumerate((
            ({"blk.0.attn_k.weight.lora_a": a, "blk.0.attn_k.weight.lora_b": b},
             r"blk.0.attn_k.weight has lora_a \(8, 576\) and lora_b \(576, 8\)"),
            ({"blk.99.attn_q.weight.lora_a": a}, "blk.99.attn_q.weight.lora_a is not the lora_a or lora_b"),
            ({"blk.0.attn_q.weight.lora_a": a}, "blk.0.attn_q.weight has only .lora_a"))):
        path = _adapter(tmp_path / f"bad{number}.lora.gguf", tensors)
        with pytest.raises(merge.AdapterError, match=reason):
            merge.lora_pairs(path, merge.open_adapter(path), base)
