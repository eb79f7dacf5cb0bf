import subprocess
import sys
from pathlib import Path

ROSLM = str(Path(sys.executable).parent / "roslm")


def check(tmp_path, program, *args):
    path = tmp_path / "program.py"
    path.write_text(program)
    return subprocess.run([ROSLM, "check", str(path), *args], capture_output=True, text=True, timeout=60)


def test_check_prints_the_planned_actions(tmp_path):
    result = check(tmp_path, "```python\naw.set_yaw(90)\naw.fly_to([0, 4, -10])\n```\n")
    assert result.returncode == 0, result.stderr
    assert "ACCEPTED: 2 actions" in result.stdout
    assert "dyaw=+90.0" in result.stdout and "dy=+4.00" in result.stdout


def test_check_exits_non_zero_with_the_reason(tmp_path):
    result = check(tmp_path, "import subprocess\n")
    assert result.returncode == 1
    assert "REJECTED: line 1, col 0: only 'import math' is allowed" in result.stdout


def test_check_uses_the_start_pose(tmp_path):
    result = check(tmp_path, "aw.land()", "--start", "0", "0", "0", "0")
    assert result.returncode == 1
    assert "airborne" in result.stdout


def test_export_refuses_weights_that_do_not_match_the_adapters(tmp_path):
    result = subprocess.run([ROSLM, "export", "--adapter", str(tmp_path / "a"), "--adapter", str(tmp_path / "b"),
                             "--weights", "1", "--out", str(tmp_path / "mean.gguf")],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert "1 weights for 2 adapters" in result.stderr
    assert not (tmp_path / "mean.gguf").exists()


def test_check_plans_a_rover_program_under_the_rover_profile(tmp_path):
    result = check(tmp_path, "gv.move(2, 0)\ngv.turn(90)\n", "--profile", "rover")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "ACCEPTED: 2 actions" in result.stdout and "dx=+2.00" in result.stdout and "dyaw=+90.0" in result.stdout
    assert check(tmp_path, "gv.move(2, 0)\n").returncode == 1  # a gv program is not a drone program


def test_a_prompt_style_of_another_profile_is_refused(tmp_path):
    export = subprocess.run([ROSLM, "export", "--adapter", str(tmp_path / "a"), "--profile", "rover",
                             "--prompt-style", "compact", "--out", str(tmp_path / "x.gguf")],
                            capture_output=True, text=True, timeout=60)
    assert export.returncode == 2 and "not the rover's" in export.stderr
    evaluate = subprocess.run([ROSLM, "eval", "--profile", "rover", "--suite", "rover_basic", "--source", "reference",
                               "--prompt-style", "compact", "--out", str(tmp_path / "eval")],
                              capture_output=True, text=True, timeout=120)
    assert evaluate.returncode == 2 and "rover-compact" in evaluate.stderr
