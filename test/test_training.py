"""Training mechanics on the real base model: SFT with resume, GRPO, GGUF export, the rewards."""
import json

import pytest

from ro_slm_ros.evaluation.sources import ChatEndpoint
from ro_slm_ros.synthesis.run import SynthConfig, synthesize
from ro_slm_ros.training.common import load_config
from ro_slm_ros.training.rewards import PARTIAL_CREDIT, JudgeReward, execution_reward

PLAN = [[0, 0, 0, 90], [0, 4, 0, 0]]
RIGHT = ("import math\naw.set_yaw(aw.get_yaw() + 90)\nx, y, z = aw.get_drone_position()\n"
         "yaw = math.radians(aw.get_yaw())\naw.fly_to([x + 4 * math.cos(yaw), y + 4 * math.sin(yaw), z])\n")


def test_execution_reward_full_partial_and_rejected():
    assert execution_reward(f"```python\n{RIGHT}```", PLAN) == 1.0
    assert execution_reward("aw.set_yaw(90)\n", PLAN) == pytest.approx(PARTIAL_CREDIT * 0.5)
    assert execution_reward(RIGHT + "aw.set_yaw(0)\n", PLAN) == pytest.approx(PARTIAL_CREDIT)  # an extra turn
    assert execution_reward("import os\n", PLAN) == 0.0
    assert execution_reward("aw.fly_up(3)\n", PLAN) == 0.0


def test_judge_reward_over_a_real_endpoint(chat_server):
    judge = JudgeReward(ChatEndpoint(chat_server, "smollm2"))
    reward = judge("Turn to face east, then fly 4 m forward in the body frame.", RIGHT, RIGHT)
    assert reward in (0.0, 1.0)
    assert judge.failed_calls == 0
    assert (judge.unparsed == 1) == (reward == 0.0 and bool(judge.rejected))
    unreachable = JudgeReward(ChatEndpoint("http://127.0.0.1:9/v1", "none", retries=1, timeout_s=1))
    assert unreachable("x", RIGHT, RIGHT) == 0.0 and unreachable.failed_calls == 1


@pytest.fixture(scope="module")
def tiny_sft(tmp_path_factory):
    from ro_slm_ros.training.sft import SFTConfig, train

    root = tmp_path_factory.mktemp("train")
    synthesize(SynthConfig(plans=20, wordings_per_plan=1, scenarios_per_plan=0, val_fraction=0.2), root / "data", 0)
    settings = {"dataset": str(root / "data"), "out": str(root / "sft"), "max_train_examples": 8,
                "batch_size": 4, "epochs": 1.0, "checkpoint_every": 1, "val_examples": 4, "max_length": 384}
    train(load_config(SFTConfig, None, settings))
    first = json.loads((root / "sft" / "summary.json").read_text())
    train(load_config(SFTConfig, None, {**settings, "epochs": 2.0}))  # resumes from the checkpoint
    second = json.loads((root / "sft" / "summary.json").read_text())
    return root, first, second


def test_sft_trains_checkpoints_and_resumes(tiny_sft):
    root, first, second = tiny_sft
    assert first["steps"] == 2 and first["resumed_from_step"] == 0
    assert second["steps"] == 4 and second["resumed_from_step"] == 2
    history = [json.loads(line) for line in (root / "sft" / "loss.jsonl").read_text().splitlines()]
    assert [h["step"] for h in history] == [1, 2, 3, 4]
    assert (root / "sft" / "loss.png").stat().st_size > 0
    assert (root / "sft" / "adapter" / "adapter_model.safetensors").is_file()
    assert second["val_loss"] is not None


def test_a_second_sft_stage_starts_from_the_first_stage_adapter(tiny_sft):
    import torch
    from safetensors.torch import load_file

    from ro_slm_ros.training.sft import SFTConfig, train

    root, _, _ = tiny_sft
    stage1 = root / "sft" / "adapter"
    # at learning rate 0 a second stage must hand back exactly the weights it started from
    stage2 = train(load_config(SFTConfig, None, {
        "dataset": str(root / "data"), "out": str(root / "stage2"), "init_adapter": str(stage1),
        "learning_rate": 0.0, "max_train_examples": 4, "batch_size": 4, "val_examples": 0, "max_length": 384}))
    before = load_file(stage1 / "adapter_model.safetensors")
    after = load_file(stage2 / "adapter_model.safetensors")
    assert before.keys() == after.keys()
    assert any("lora_B" in name and before[name].abs().sum() > 0 for name in before)  # not a fresh LoRA
    assert all(torch.equal(before[name], after[name]) for name in before)


def test_the_mean_of_adapters_changes_the_model_by_the_mean_of_their_changes(tiny_sft, tmp_path):
    import shutil

    import pytest
    import torch
    from peft import PeftModel
    from safetensors.torch import load_file, save_file

    from ro_slm_ros.training.common import load_base, prompt_ids
    from ro_slm_ros.training.export import average_adapters

    root, _, _ = tiny_sft
    first = root / "sft" / "adapter"

    def scaled(factor, name):  # the first adapter with every B times factor: factor times its change
        out = tmp_path / name
        out.mkdir()
        shutil.copy(first / "adapter_config.json", out)
        tensors = load_file(first / "adapter_model.safetensors")
        save_file({n: factor * t if ".lora_B." in n else t for n, t in tensors.items()},
                  out / "adapter_model.safetensors")
        return out

    mean = average_adapters([first, scaled(2.0, "double")], [1.0, 3.0], tmp_path / "mean")
    assert json.loads((mean / "adapter_config.json").read_text())["r"] == 32
    model, tokenizer = load_base("")
    ids = torch.tensor([prompt_ids(tokenizer, "Fly 3 meters north, then land.", "compact")])
    model = PeftModel.from_pretrained(model, mean, adapter_name="mean")
    model.load_adapter(scaled(1.75, "expected"), adapter_name="expected")  # 0.25 * 1 + 0.75 * 2
    model.load_adapter(first, adapter_name="first")
    logits = {}
    with torch.no_grad():
        for name in ("mean", "expected", "first"):
            model.set_adapter(name)
            logits[name] = model(input_ids=ids).logits
    assert torch.allclose(logits["mean"], logits["expected"], atol=1e-4)
    assert not torch.allclose(logits["mean"], logits["first"], atol=1e-3)

    config = json.loads((first / "adapter_config.json").read_text())
    other_scale = scaled(1.0, "other_scale")
    (other_scale / "adapter_config.json").write_text(json.dumps({**config, "lora_alpha": config["lora_alpha"] * 2}))
    with pytest.raises(ValueError, match="alpha / r"):
        average_adapters([first, other_scale], [1.0, 1.0], tmp_path / "refused")


def test_grpo_runs_from_the_sft_adapter(tiny_sft):
    from ro_slm_ros.training.grpo import GRPOConfig, train

    root, _, _ = tiny_sft
    config = load_config(GRPOConfig, None, {"adapter": str(root / "sft" / "adapter"), "dataset": str(root / "data"),
                                            "out": str(root / "grpo"), "steps": 2, "group_size": 2,
                                            "max_new_tokens": 48, "checkpoint_every": 1})
    adapter = train(config)
    rewards = [json.loads(line) for line in (root / "grpo" / "rewards.jsonl").read_text().splitlines()]
    assert len(rewards) == 2 and all(0.0 <= r["reward_mean"] <= 1.0 for r in rewards)
    assert (adapter / "adapter_model.safetensors").is_file()
    assert (root / "grpo" / "rewards.png").is_file()


def test_export_gives_a_gguf_adapter_that_llama_cpp_runs_like_the_hf_model(tiny_sft):
    from ro_slm_ros.training.export import export

    root, _, _ = tiny_sft
    report = export(root / "sft" / "adapter", "", root / "lora.gguf", None,
                    ["Climb 4 meters, then turn 60 degrees counterclockwise."], "compact")
    assert (root / "lora.gguf").stat().st_size > 1_000_000
    check = report["check_adapter"]
    assert check["n"] == 1 and check["rows"][0]["gguf"]
    assert check["same_actions"] == 1, check["rows"]
