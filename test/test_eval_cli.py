import json
import subprocess
import sys
from pathlib import Path

ROSLM = str(Path(sys.executable).parent / "roslm")


def test_eval_reference_source_writes_results_report_and_scores_100(tmp_path):
    out = tmp_path / "eval"
    result = subprocess.run([ROSLM, "eval", "--suite", "basic", "--suite", "advanced", "--source", "reference",
                             "--runs", "2", "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    results = json.loads((out / "results.json").read_text())
    for name in ("basic", "advanced"):
        suite = results["suites"][name]
        assert suite["reference_rule"] == {"sr": 1.0, "completeness": 1.0}
        assert suite["strict"] == {"sr": 1.0, "completeness": 1.0}
    assert set(results["suites"]["advanced"]["by_level"]) == {"Low", "Medium", "High", "Very High"}
    assert "| advanced | 20 | 100.0 / 100.0 | 100.0 / 100.0 | 70.0 / 83.7 |" in (out / "report.md").read_text()


def test_eval_plots_failed_tasks(tmp_path):
    suite = tmp_path / "wrong.jsonl"
    suite.write_text(json.dumps({"id": "t", "instruction": "turn", "expected": [[0, 0, 0, 90]], "level": None,
                                 "reference": "aw.set_yaw(270)"}) + "\n")
    out = tmp_path / "eval"
    subprocess.run([ROSLM, "eval", "--suite", str(suite), "--source", "reference", "--out", str(out)],
                   check=True, capture_output=True, timeout=120)
    results = json.loads((out / "results.json").read_text())
    row = results["suites"]["wrong"]["tasks"][0]
    assert not row["strict"]["success"] and "flew" in row["reason"]
    assert (out / row["plot"]).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_eval_rover_profile_scores_the_rover_references_100_and_a_drone_program_0(tmp_path):
    out = tmp_path / "eval"
    result = subprocess.run([ROSLM, "eval", "--profile", "rover", "--suite", "rover_basic", "--suite", "rover_advanced",
                             "--source", "reference", "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    results = json.loads((out / "results.json").read_text())
    assert results["profile"] == "rover"
    for name in ("rover_basic", "rover_advanced"):
        assert results["suites"][name]["strict"] == {"sr": 1.0, "completeness": 1.0}
        assert results["suites"][name]["reference_rule"] == {"sr": 1.0, "completeness": 1.0}
    # the same task with a drone program: refused by the rover's executor, scored 0
    suite = tmp_path / "drone_program.jsonl"
    suite.write_text(json.dumps({"id": "t", "instruction": "drive 1 m forward", "expected": [[1, 0, 0, 0]],
                                 "level": None, "reference": "aw.fly_to([1, 0, -10])"}) + "\n")
    subprocess.run([ROSLM, "eval", "--profile", "rover", "--suite", str(suite), "--source", "reference",
                    "--out", str(out)], check=True, capture_output=True, timeout=300)
    row = json.loads((out / "results.json").read_text())["suites"]["drone_program"]["tasks"][0]
    assert not row["strict"]["success"] and "only gv.*" in row["error"]
