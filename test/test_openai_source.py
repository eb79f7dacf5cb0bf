"""The openai source and the corrective GSCE loop over real HTTP to a local llama_cpp.server."""
import json

import pytest

from ro_slm_ros.evaluation.run import evaluate
from ro_slm_ros.chat_endpoint import ChatEndpoint, ChatEndpointError
from ro_slm_ros.evaluation.sources import OpenAISource
from ro_slm_ros.evaluation.suites import Task


def suite_file(tmp_path):
    path = tmp_path / "two.jsonl"
    rows = [{"id": "up", "instruction": "Fly 3 meters up in the world frame.", "expected": [[0, 0, -3, 0]], "level": None},
            {"id": "east", "instruction": "Turn to face east.", "expected": [[0, 0, 0, 90]], "level": None}]
    path.write_text("".join(json.dumps(r) + "\n" for r in rows))
    return str(path)


def test_gsce_baseline_runs_end_to_end(chat_server, tmp_path):
    source = OpenAISource(ChatEndpoint(chat_server, "smollm2"), max_tokens=200)
    results = evaluate([suite_file(tmp_path)], source, 1, tmp_path / "out")
    assert results["source"]["kind"] == "openai"
    assert results["suites"]["two"]["n"] == 2
    assert (tmp_path / "out" / "report.md").read_text().startswith("# Evaluation: openai")
    assert all("generation failed" not in (row.get("error") or "") for row in results["suites"]["two"]["tasks"])


def test_corrective_loop_generates_evaluates_and_refines(chat_server):
    source = OpenAISource(ChatEndpoint(chat_server, "smollm2"), rounds=1, max_tokens=200)
    task = Task("east", "Turn to face east.", [[0, 0, 0, 90]])
    generation = source.generate(task, 0)
    transcript = source.last_transcript
    assert transcript[0]["round"] == 0 and transcript[0]["program"]
    verdicts = [entry for entry in transcript if "verdict" in entry]
    assert verdicts and all(entry["moves"] for entry in verdicts)
    refinements = [entry for entry in transcript[1:] if "program" in entry]
    assert len(refinements) == sum(not v["accepted"] for v in verdicts)
    assert generation.completion_tokens > 0


def test_unreachable_endpoint_retries_then_fails_the_task(tmp_path):
    endpoint = ChatEndpoint("http://127.0.0.1:9/v1", "none", retries=2, timeout_s=1)
    with pytest.raises(ChatEndpointError, match="127.0.0.1:9"):
        endpoint.chat([{"role": "user", "content": "hi"}], 0.0)
    results = evaluate([suite_file(tmp_path)], OpenAISource(endpoint), 1, tmp_path / "out")
    rows = results["suites"]["two"]["tasks"]
    assert all(row["error"].startswith("generation failed") for row in rows)
    assert results["suites"]["two"]["strict"]["sr"] == 0.0
