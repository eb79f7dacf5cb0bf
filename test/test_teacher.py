"""The LLM-teacher path over real HTTP to a local llama_cpp.server: mechanics and reject counting."""
import json

from ro_slm_ros.chat_endpoint import ChatEndpoint
from ro_slm_ros.synthesis.programs import verify
from ro_slm_ros.synthesis.run import SynthConfig, synthesize
from ro_slm_ros.synthesis.teacher import Teacher, numbers_in, parse_instructions


def test_parses_json_lists_and_numbered_lists():
    assert parse_instructions('Sure: [{"complexity": "simple", "instruction": "Fly 3 m up."}, "Face east."]') == \
        ["Fly 3 m up.", "Face east."]
    assert parse_instructions("1. Fly 3 m up.\n2) Face east.\n- Turn left 30 degrees.") == \
        ["Fly 3 m up.", "Face east.", "Turn left 30 degrees."]
    assert parse_instructions("no list here") == []


def test_rewrite_check_compares_numbers_across_words_and_digits():
    assert numbers_in("Fly five metres north, then turn 90 degrees.") == numbers_in("fly 5 m north; turn 90 deg")
    assert numbers_in("Fly 5 m north.") != numbers_in("Fly 5 m north, then 5 m east.")


def test_teacher_synthesis_counts_every_proposal(chat_server, tmp_path):
    teacher = Teacher(ChatEndpoint(chat_server, "smollm2", timeout_s=120), corrective_rounds=1, max_tokens=160)
    config = SynthConfig(plans=30, teacher_batches=1, teacher_counts={"simple": 2})
    stats = synthesize(config, tmp_path, seed=0, teacher=teacher)
    report = stats["teacher"]
    assert report["batches"] == 1
    rejected = sum(report["rejected"].values())
    assert rejected + report["pairs_accepted"] >= 1  # every request ends in pairs or counted rejects
    rows = [json.loads(line) for split in ("train", "val")
            for line in (tmp_path / f"{split}.jsonl").read_text().splitlines()]
    for row in rows:
        if row["meta"]["family"] == "teacher":
            assert verify(row["messages"][2]["content"], row["meta"]["plan"]).ok
