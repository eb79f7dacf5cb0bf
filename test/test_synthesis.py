"""roslm synth: execution-verified pairs, decontamination, plan-level splits, determinism, comments."""
import io
import json
import random
import tokenize

import pytest

from ro_slm_ros.cli import main
from ro_slm_ros.synthesis.decontamination import Decontaminator
from ro_slm_ros.synthesis.programs import compile_program, strip_comments, verify
from ro_slm_ros.synthesis.run import Admission, SynthConfig, benchmark_instructions, synthesize
from ro_slm_ros.synthesis.tasks import (OPPOSITE, Move, Square, TakeOff, TaskSampler, SamplerConfig, Turn,
                                        expected_transitions)


def read(path):
    return [json.loads(line) for line in path.read_text().splitlines()]


def has_comment(code):
    return any(t.type == tokenize.COMMENT for t in tokenize.generate_tokens(io.StringIO(code).readline))


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    out = tmp_path_factory.mktemp("synth")
    stats = synthesize(SynthConfig(plans=300), out, seed=7, tokenizer=lambda text: text.split())
    return out, stats


def test_every_pair_reverifies_by_execution(dataset):
    out, stats = dataset
    rows = read(out / "train.jsonl") + read(out / "val.jsonl")
    assert len(rows) == stats["pairs"]["train"] + stats["pairs"]["val"] > 600
    for row in rows:
        code = row["messages"][2]["content"]
        assert verify(code, row["meta"]["plan"]).ok, (row["messages"][1]["content"], code)


def test_wrong_code_fails_verification():
    steps = (Turn(by=90), Move("body", "forward", 4))
    plan = expected_transitions(steps)
    assert plan == [[0, 0, 0, 90], [0, 4, 0, 0]]
    assert verify(compile_program(steps), plan).ok
    wrong = compile_program((Turn(by=90), Move("world", "forward", 4)))
    assert not verify(wrong, plan).ok
    assert "expected" in verify("aw.set_yaw(90)\n", plan).reason


def test_square_families_compile_to_loops_that_match_the_benchmark_conventions():
    # advanced-05: a clockwise square, facing the inside on each side
    square = Square(("forward", "right", "backward", "left"), 5, heading="inside")
    steps = (TakeOff(), Move("world", "up", 5), square)
    assert expected_transitions(steps) == [
        [0, 0, -5, 0], [0, 0, 0, 90], [5, 0, 0, 0], [0, 0, 0, 90], [0, 5, 0, 0], [0, 0, 0, 90],
        [-5, 0, 0, 0], [0, 0, 0, 90], [0, -5, 0, 0]]
    code = compile_program(steps)
    assert "legs = [(5, 0), (0, 5), (-5, 0), (0, -5)]" in code
    assert "aw.set_yaw(math.degrees(math.atan2(next_dy, next_dx)))" in code
    assert verify(code, expected_transitions(steps)).ok


def test_leg_headings_are_one_fixed_line_per_rule_whatever_the_turning_sense():
    heading_line = {"travel": "aw.set_yaw(math.degrees(math.atan2(dy, dx)))",
                    "opposite": "aw.set_yaw(math.degrees(math.atan2(dy, dx)) + 180)",
                    "inside": "aw.set_yaw(math.degrees(math.atan2(next_dy, next_dx)))"}
    clockwise = ("forward", "right", "backward", "left")
    counterclockwise = ("right", "forward", "left", "backward")
    for legs in (clockwise, counterclockwise, ("backward", "left", "forward", "right")):
        for rule, line in heading_line.items():
            steps = (TakeOff(), Move("world", "up", 5), Square(legs, 6, heading=rule))
            code = compile_program(steps)
            assert f"    {line}\n" in code, code
            assert verify(code, expected_transitions(steps)).ok, code
    inside = [compile_program((Square(legs, 6, heading="inside"),)) for legs in (clockwise, counterclockwise)]
    assert [code.count("set_yaw") for code in inside] == [1, 1]


def test_a_square_described_by_its_relation_to_the_first_derives_its_legs_in_one_line():
    first = Square(("forward", "right", "backward", "left"), 5, heading="inside")
    second_legs = {"repeat": first.legs, "reverse": ("right", "forward", "left", "backward"),
                   "mirror-x": ("forward", "left", "backward", "right"), "mirror-y": ("backward", "right", "forward", "left")}
    derive_line = {"repeat": None, "reverse": "legs = [(-dx, -dy) for dx, dy in reversed(legs)]",
                   "mirror-x": "legs = [(dx, -dy) for dx, dy in legs]", "mirror-y": "legs = [(-dx, dy) for dx, dy in legs]"}
    for relation, legs in second_legs.items():
        second = Square(legs, 5, heading="travel", relation=relation)
        steps = (TakeOff(), Move("world", "up", 5), first, Move("world", "up", 5), second)
        code = compile_program(steps)
        assert code.count("legs = [(5, 0), (0, 5), (-5, 0), (0, -5)]") == 1, code
        assert code.count("legs = ") == (1 if derive_line[relation] is None else 2), code
        if derive_line[relation]:
            assert derive_line[relation] + "\n" in code
        assert verify(code, expected_transitions(steps)).ok, code
    # figure-8s (advanced-08 and advanced-18): the second square starts against the first's second
    # leg, so it is the first's legs in reverse order; starting against its first leg, negated
    left_rear = Square(("left", "backward", "right", "forward"), 5, heading="travel", quadrant=("left", "backward"))
    right_front = Square(("forward", "right", "backward", "left"), 5, heading="travel", relation="figure-8")
    steps = (TakeOff(), Move("world", "up", 5), left_rear, right_front)
    code = compile_program(steps)
    assert "legs = [(dx, dy) for dx, dy in reversed(legs)]\n" in code and verify(code, expected_transitions(steps)).ok
    assert expected_transitions(steps)[9:12] == [[5, 0, 0, 0], [0, 0, 0, 90], [0, 5, 0, 0]]
    starting_right = Square(("right", "forward", "left", "backward"), 5, heading="travel", relation="figure-8")
    steps = (left_rear, starting_right)
    code = compile_program(steps)
    assert "legs = [(-dx, -dy) for dx, dy in legs]\n" in code and verify(code, expected_transitions(steps)).ok
    # a square that only looks like a repeat (no square before it) still lists its legs
    alone = compile_program((Square(first.legs, 5, relation="repeat"),))
    assert "legs = [(5, 0), (0, 5), (-5, 0), (0, -5)]" in alone


def test_splits_are_by_plan_and_stats_report_what_the_issue_asks(dataset):
    out, stats = dataset
    train_plans = {repr(r["meta"]["plan"]) for r in read(out / "train.jsonl")}
    val_plans = {repr(r["meta"]["plan"]) for r in read(out / "val.jsonl")}
    assert val_plans and not train_plans & val_plans
    assert stats["val_plans_in_train"] == 0
    assert stats["verification"]["failed"] == 0 and stats["verification"]["checked"] >= 300
    assert {"simple", "square", "figure-8"} <= set(stats["by_family"]["train"])
    assert set(stats["by_wording"]["train"]) == {"plain", "augmented"}
    assert stats["tokens"]["train"]["code"]["max"] > 0
    assert stats["decontamination"]["benchmark_instructions"] == 128
    assert stats["decontamination"]["kept_containment"]["max"] < 0.5
    row = read(out / "train.jsonl")[0]
    assert [m["role"] for m in row["messages"]] == ["system", "user", "assistant"]
    assert set(row["meta"]) >= {"family", "complexity", "plan", "wording", "seed"}


def test_same_seed_same_dataset_and_other_seed_differs(tmp_path):
    config = SynthConfig(plans=60)
    synthesize(config, tmp_path / "a", seed=3)
    synthesize(config, tmp_path / "b", seed=3)
    synthesize(config, tmp_path / "c", seed=4)
    assert (tmp_path / "a" / "train.jsonl").read_bytes() == (tmp_path / "b" / "train.jsonl").read_bytes()
    assert (tmp_path / "a" / "stats.json").read_text() == (tmp_path / "b" / "stats.json").read_text()
    assert (tmp_path / "a" / "train.jsonl").read_bytes() != (tmp_path / "c" / "train.jsonl").read_bytes()


def test_default_dataset_has_no_comment_and_keep_comments_has_them(dataset, tmp_path):
    out, _ = dataset
    codes = [r["messages"][2]["content"] for r in read(out / "train.jsonl")]
    assert not any(has_comment(code) for code in codes)
    commented = synthesize(SynthConfig(plans=40, keep_comments=True), tmp_path / "c", seed=1)
    rows = read(tmp_path / "c" / "train.jsonl")
    assert commented["pairs"]["train"] and all(has_comment(r["messages"][2]["content"]) for r in rows)
    assert all(verify(r["messages"][2]["content"], r["meta"]["plan"]).ok for r in rows)


def test_comment_stripping_keeps_code_and_strings():
    source = "# start\nx = 1  # one\nprint('# not a comment')\n    # indented\n"
    assert strip_comments(source) == "x = 1\nprint('# not a comment')\n"


def test_decontamination_catches_a_planted_instruction_and_a_light_paraphrase():
    admission = Admission(Decontaminator(benchmark_instructions()))
    planted = "Turn 90 degrees clockwise, then fly 4 meters forward in the drone's body frame."  # basic-12
    paraphrase = "Rotate 90° clockwise and then fly four metres forwards in the drone's body frame."
    real_world = ("The drone is going to carry out an inspection flight above an empty parking lot. First, take "
                  "off and ascend 5 meters in the world frame to reach a safe inspection height.")
    novel = "Climb 7 m, face the local west, then slide 3 m to the right in the body frame."
    assert not admission.admit(planted)
    assert not admission.admit(paraphrase)
    assert not admission.admit(real_world)
    assert admission.admit(novel)
    assert admission.excluded["exact"] == 1 and sum(admission.excluded.values()) == 3


def test_sampler_respects_the_policies():
    sampler = TaskSampler(SamplerConfig(), random.Random(0))
    for _ in range(300):
        spec = sampler.simple()
        for step in spec.steps:
            if isinstance(step, Move):
                assert 3 <= step.distance <= 9
            if isinstance(step, Turn) and step.by is not None:
                assert step.by % 30 == 0
        assert 1 <= len([s for s in spec.steps if isinstance(s, (Move, Turn))]) <= 5


def test_figure8_crossing_sets_how_the_second_square_starts():
    def second_squares(crossing):
        config = SamplerConfig(square_families={"figure-8": 1.0}, figure8_crossing=crossing)
        sampler = TaskSampler(config, random.Random(3))
        for _ in range(40):
            first, second = [s for s in sampler.square_task().steps if isinstance(s, Square)]
            assert second.quadrant == tuple(OPPOSITE[d] for d in first.quadrant)
            yield first, second
    # straight on through the crossing: the first square's legs in reverse order, turning the other way
    assert all(second.legs == tuple(reversed(first.legs)) for first, second in second_squares(1.0))
    assert all(second.legs == tuple(OPPOSITE[leg] for leg in first.legs) for first, second in second_squares(0.0))


def test_unknown_setting_is_an_error(tmp_path):
    path = tmp_path / "synth.yaml"
    path.write_text("plans: 10\nwordings: 3\n")
    with pytest.raises(ValueError, match="wordings"):
        SynthConfig.load(path)


def test_cli_writes_the_dataset_with_base_tokenizer_counts(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["synth", "--out", str(tmp_path / "d"), "--plans", "40", "--seed", "2"])
    assert exit_info.value.code == 0
    stats = json.loads((tmp_path / "d" / "stats.json").read_text())
    assert stats["plans"] == 40 and stats["tokens"]["train"]["instruction"]["mean"] > 5
    assert "train" in capsys.readouterr().out


def test_stats_do_not_depend_on_the_hash_seed(tmp_path):
    import os
    import subprocess
    import sys

    outputs = []
    for hash_seed in ("1", "2"):
        out = tmp_path / hash_seed
        code = ("from pathlib import Path; from ro_slm_ros.synthesis.run import SynthConfig, synthesize; "
                f"synthesize(SynthConfig(plans=200), Path({str(out)!r}), seed=5)")
        subprocess.run([sys.executable, "-c", code], check=True, env={**os.environ, "PYTHONHASHSEED": hash_seed})
        outputs.append((out / "stats.json").read_text())
    assert outputs[0] == outputs[1]
