"""roslm synth: execution-verified pairs, decontamination, plan-level splits, determinism, comments."""
import hashlib
import io
import json
import math
import random
import re
import tokenize
from pathlib import Path

import pytest

from ro_slm_ros.cli import main
from ro_slm_ros.config import shipped_models
from ro_slm_ros.synthesis.decontamination import Decontaminator
from ro_slm_ros.prompt import chat_messages, program_text
from ro_slm_ros.synthesis.programs import PROGRAM_STYLE_PROMPTS, compile_program, compile_table, strip_comments, verify
from ro_slm_ros.synthesis.run import Admission, SynthConfig, benchmark_instructions, dev_suite_paths, synthesize
from ro_slm_ros.synthesis.tasks import (OPPOSITE, Again, Land, Move, Offset, Repeat, Retrace, Return, Shape, Square,
                                        TakeOff, TaskSampler, SamplerConfig, TaskSpec, Turn, expected_transitions)


ROOT = Path(__file__).resolve().parent.parent


def read(path):
    return [json.loads(line) for line in path.read_text().splitlines()]


def verified_rows(config, out, seed):
    """A synthesis run's stats and train rows, after checking that no pair failed verification and
    that every row's program flies its plan."""
    stats = synthesize(config, out, seed=seed)
    assert stats["verification"]["failed"] == 0
    rows = read(out / "train.jsonl")
    for row in rows:
        assert verify(program_text(row["messages"][2]["content"], "moves"), row["meta"]["plan"]).ok
    return stats, rows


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
        main(["synth", "--out", str(tmp_path / "d"), "--set", "plans=40", "--seed", "2"])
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


# compositional synthesis ------------------------------------------------------------------------------
COMPOSITIONAL_FORMS = {"repetition", "repetition-times", "repetition-twice", "repetition-again", "return-direct",
                       "return-point", "retrace", "reference", "clause-order", "diagonal-2-axis", "diagonal-3-axis",
                       "slanted", "body", "world", "vertical", "turn", "heading", "square", "rectangle", "triangle",
                       "polygon", "zig-zag", "heading-held", "heading-travel", "heading-tail", "heading-inward",
                       "heading-outward", "heading-turn", "steps-1", "steps-8", "takeoff", "land"}
# measured: ~0.2% with 400 plans (every form id is nearly unique); the ordering forms' commonest
# ~10%, the commonest clause template ~2%; the bounds leave room for seeds
MAX_TEMPLATE_SHARE = 0.02
MAX_ORDERING_FORM_SHARE = 0.2
MAX_CLAUSE_TEMPLATE_SHARE = 0.05


def compositional_config(**overrides):
    return SynthConfig(plans=400, compositional_share=1.0, sampler=SamplerConfig(distance_m=(2, 12)), **overrides)


@pytest.fixture(scope="module", params=["blocks", "moves", "table"])
def compositional(request, tmp_path_factory):
    out = tmp_path_factory.mktemp(f"compositional-{request.param}")
    stats = synthesize(compositional_config(program_style=request.param), out, seed=11)
    return out, stats, request.param


def test_each_compositional_form_appears_and_every_sample_verifies(compositional):
    out, stats, style = compositional
    rows = read(out / "train.jsonl") + read(out / "val.jsonl")
    assert stats["verification"]["failed"] == 0 and len(rows) > 1000
    seen = {}
    prompt = PROGRAM_STYLE_PROMPTS[style]
    for row in rows:
        answer = row["messages"][2]["content"]
        assert row["messages"][0]["content"] == chat_messages("", prompt)[0]["content"]
        assert verify(program_text(answer, prompt), row["meta"]["plan"]).ok, (row["messages"][1]["content"], answer)
        for form in row["meta"]["forms"]:
            seen[form] = seen.get(form, 0) + 1
        if style == "table":  # the answer is the table alone: one line, no loop, no import
            assert answer.startswith("steps = [") and answer.count("\n") == 1 and "aw." not in answer, answer
        if style == "moves":  # body-frame moves are aw.move calls, never the body-to-world line
            assert "math.sin(yaw)" not in answer and "forward, right, up =" not in answer, answer
    if style == "moves":
        assert sum("aw.move(" in row["messages"][2]["content"] for row in rows) > len(rows) / 2
    missing = COMPOSITIONAL_FORMS - set(seen)
    assert not missing, missing
    assert all(seen[form] >= 3 for form in COMPOSITIONAL_FORMS), seen
    assert stats["templates"]["forms"] == dict(sorted(seen.items()))


def test_no_template_covers_more_than_a_small_share(compositional):
    _, stats, _ = compositional
    templates = stats["templates"]
    assert templates["compositional_rows"] == templates["rows"]
    assert 0 < templates["max_template_share"] <= MAX_TEMPLATE_SHARE
    assert templates["max_skeleton_share"] <= MAX_TEMPLATE_SHARE
    assert templates["max_ordering_form_share"] <= MAX_ORDERING_FORM_SHARE
    assert templates["max_clause_template_share"] <= MAX_CLAUSE_TEMPLATE_SHARE


def test_compositional_rows_record_their_form_and_legacy_rows_do_not(dataset):
    out, stats = dataset
    row = read(out / "train.jsonl")[0]
    assert "form" not in row["meta"] and "forms" not in row["meta"]
    assert 0 < stats["templates"]["max_template_share"] < 1 and stats["templates"]["compositional_rows"] == 0


def test_table_style_verifies_on_the_classic_families_too(tmp_path):
    stats = synthesize(SynthConfig(plans=120, program_style="table"), tmp_path, seed=2)
    rows = read(tmp_path / "train.jsonl") + read(tmp_path / "val.jsonl")
    assert stats["verification"]["failed"] == 0 and {"simple", "figure-8"} <= {r["meta"]["family"] for r in rows}
    for row in rows:
        answer = row["messages"][2]["content"]
        assert answer.startswith("steps = [") and verify(program_text(answer, "table"), row["meta"]["plan"]).ok, answer


def test_table_answers_become_programs_only_under_a_table_prompt():
    answer = '```python\nsteps = [("world", 5, 0, 0), ("goto", 0, 0, 0)]\n```'
    assert verify(program_text(answer, "table"), [[5, 0, 0, 0], [-5, 0, 0, 0]]).ok
    assert program_text(answer, "compact") == 'steps = [("world", 5, 0, 0), ("goto", 0, 0, 0)]'  # flies nothing


def test_the_rover_has_no_table_style(tmp_path):
    path = tmp_path / "synth.yaml"
    path.write_text("profile: rover\nprogram_style: table\n")
    with pytest.raises(ValueError, match="blocks"):
        SynthConfig.load(path)


def test_unknown_program_style_is_an_error(tmp_path):
    path = tmp_path / "synth.yaml"
    path.write_text("program_style: prose\n")
    with pytest.raises(ValueError, match="prose"):
        SynthConfig.load(path)


def test_compositional_yaml_loads():
    config = SynthConfig.load(Path(__file__).parent.parent / "config" / "synth_compositional.yaml")
    assert config.compositional_share == 0.7 and config.program_style == "blocks"


def both_styles(steps):
    plan = expected_transitions(steps)
    for code in (compile_program(steps), program_text(compile_table(steps), "table")):
        assert verify(code, plan).ok, code
    return plan


def test_diagonals_are_one_move_and_slants_go_along_the_slope():
    assert both_styles((Offset("world", 6, 4, 0),)) == [[6, 4, 0, 0]]  # 6 m north and 4 m east at once
    assert both_styles((Offset("world", 6, -4, 2),)) == [[6, -4, -2, 0]]
    assert both_styles((Turn(to=90), Offset("body", 5, 3, -2))) == [[0, 0, 0, 90], [-3, 5, 2, 0]]
    assert "aw.fly_to([x + 6, y + 4, z])" in compile_program((Offset("world", 6, 4, 0),))
    # 10 m toward the west along a line 30 degrees below the horizontal
    plan = both_styles((Move("world", "left", 10, vertical="down", angle=30),))
    assert plan == [[0, round(-10 * math.cos(math.radians(30)), 6), 5, 0]]


def test_shapes_loop_over_their_legs_with_each_heading_rule():
    rectangle = Shape("rectangle", (10, 5, 10, 5), start=0.0, sense=1, heading="inward")
    plan = both_styles((rectangle,))
    assert plan == [[0, 0, 0, 90], [10, 0, 0, 0], [0, 0, 0, 90], [0, 5, 0, 0], [0, 0, 0, 90], [-10, 0, 0, 0],
                    [0, 0, 0, 90], [0, -5, 0, 0]]
    code = compile_program((rectangle,))
    assert "legs = [(10, 0), (0, 5), (-10, 0), (0, -5)]" in code and code.count("aw.fly_to") == 1
    outward = both_styles((Shape("rectangle", (10, 5, 10, 5), 0.0, 1, "outward"),))
    assert outward[0] == [0, 0, 0, -90]
    # a triangle started east, counterclockwise: legs on bearings 90, 330, 210
    triangle = Shape("triangle", (6, 6, 6), start=90.0, sense=-1, heading="travel")
    plan = both_styles((triangle,))
    assert [t[3] for t in plan if t[3]] == [90, -120, -120]
    assert "for bearing in [90, 330, 210]]" in compile_program((triangle,))
    for rule in ("held", "travel", "tail", "inward", "outward"):
        for kind, lengths in (("polygon", (4,) * 6), ("square", (5,) * 4), ("triangle", (7,) * 3)):
            for sense in (1, -1):
                both_styles((Turn(to=270), Shape(kind, lengths, 180.0, sense, rule)))
        both_styles((Shape("zigzag", (5,) * 4, 0.0, 1, rule if rule in ("held", "travel", "tail") else "held",
                           angle=45),))
    held = both_styles((Turn(to=270), Shape("square", (5,) * 4, 0.0, 1, "held")))
    assert held == [[0, 0, 0, -90], [5, 0, 0, 0], [0, 5, 0, 0], [-5, 0, 0, 0], [0, -5, 0, 0]]
    # a body-frame hexagon: forward and 60 degrees left at each corner
    body = both_styles((Shape("polygon", (4,) * 6, 0.0, -1, "turn", frame="body"),))
    assert len(body) == 11 and body[1] == [0, 0, 0, -60]
    # the legacy square and the compositional square compile to the same program
    legacy = Square(("forward", "right", "backward", "left"), 5, heading="inside")
    assert compile_program((legacy,)) == compile_program((Shape("square", (5,) * 4, 0.0, 1, "inward"),))


def test_repetition_returns_retraces_and_references():
    strafe = Move("body", "right", 5)
    assert both_styles((Repeat((strafe,), 3),)) == [[0, 5, 0, 0]] * 3  # "strafe right 5 m, three times"
    assert "for repeat in range(3):" in compile_program((Repeat((strafe,), 3),))
    steps = (Move("world", "forward", 6), Turn(by=90), Move("body", "forward", 4), Return())
    assert both_styles(steps)[-1] == [-6, -4, 0, 0]  # "come back": one move to the start
    steps = (TakeOff(), Move("world", "forward", 6), Turn(by=90), Move("body", "forward", 4), Move("world", "up", 2),
             Retrace((4, 3, 1)))
    assert both_styles(steps)[-3:] == [[0, 0, 2, 0], [0, -4, 0, 0], [-6, 0, 0, 0]]  # newest first
    steps = (Move("world", "forward", 6), Move("world", "right", 3), Move("world", "up", 2), Return(0))
    assert both_styles(steps)[-1] == [0, -3, 2, 0]  # back to where it was after the first move
    steps = (Move("body", "forward", 3), Turn(by=-90), Again(0), Land())
    assert both_styles(steps)[2] == [0, -3, 0, 0]  # "repeat the first move", at the new heading


def test_turning_back_to_the_start_heading_facing_back_and_coming_straight_back():
    from ro_slm_ros.synthesis.language import Composer
    steps = (Turn(by=90), Move("body", "forward", 5), Turn(to=0.0, back="start"))
    plan = expected_transitions(steps)
    assert plan[-1] == [0, 0, 0, -90]
    for moves in (False, True):  # the heading read first, not the plan's start heading 0
        code = compile_program(steps, moves=moves)
        assert code.startswith("import math\nyaw0 = aw.get_yaw()\n") and code.endswith("aw.set_yaw(yaw0)\n")
        assert verify(code, plan).ok, code
    with pytest.raises(ValueError):
        compile_table(steps)
    sampler = TaskSampler(SamplerConfig(), random.Random(0))
    # facing back along the move just flown: a compass heading after a world move, a turn after a body move
    assert sampler._face_back([Move("world", "right", 7)]) == Turn(to=270.0, back="came")  # went east: face west
    assert sampler._face_back([Move("body", "left", 5)]) == Turn(by=90.0, back="came")  # the start is to the right
    assert sampler._face_back([Move("body", "forward", 5)]) == Turn(by=180.0, back="came")
    assert sampler._face_back([Move("body", "backward", 5)]) is None  # already facing it
    assert sampler._face_back([Turn(to=90.0), Move("world", "left", 5)]) is None  # already facing east
    steps = (Move("world", "forward", 6), Retrace((0,), everything=False, straight_back=True))
    assert both_styles(steps) == [[6, 0, 0, 0], [-6, 0, 0, 0]]
    composer = Composer(random.Random(1))
    said = {composer.clause_of(step, (steps, 1))[0] for step in (steps[1],) for _ in range(40)}
    assert "come straight back" in said and not any("the last" in text for text in said)


def test_the_third_moves_stage_draws_each_return_kind_and_every_sample_verifies(tmp_path):
    config = SynthConfig.load(ROOT / "config/synth_moves3.yaml", {"plans": 300})
    stats, rows = verified_rows(config, tmp_path, 3)
    forms = stats["templates"]["forms"]
    assert all(forms.get(kind, 0) >= 3 for kind in ("retrace-one", "return-heading", "face-back")), forms
    assert any("aw.set_yaw(yaw0)" in row["messages"][2]["content"] for row in rows)


def test_the_fifth_moves_stage_draws_every_repeated_group_and_words_groups_with_their_scope(tmp_path):
    """config/synth_moves5.yaml draws repeated groups of a move then a turn, two or three moves and
    a turn then a move; a group of several steps is said only where its scope is clear ("repeat
    twice: A and then B", "A and then B; fly the pair twice in all"), never "A and then B twice"."""
    config = SynthConfig.load(ROOT / "config/synth_moves5.yaml", {"plans": 300})
    stats = synthesize(config, tmp_path, seed=4)
    assert stats["verification"]["failed"] == 0
    sampler = TaskSampler(config.sampler, random.Random(4))
    shapes = set()
    for _ in range(400):
        group = sampler._repeat()
        assert group.scoped
        shapes.add(tuple("turn" if isinstance(step, Turn) else "move" for step in group.body))
    assert shapes == {("move",), ("turn", "move"), ("move", "turn"), ("move", "move"), ("move", "move", "move")}
    from ro_slm_ros.synthesis.language import Composer
    composer = Composer(random.Random(1))
    pair = Repeat((Move("body", "forward", 5), Turn(by=90)), 3)
    said = {composer.c_repeat(Repeat(pair.body, 3, scoped=True), None)[0] for _ in range(200)}
    assert said and all(text.startswith(("repeat ", "do the following ", "three times", "3 times", "thrice"))
                        or "; fly the pair " in text for text in said), said
    unscoped = {composer.c_repeat(pair, None)[0] for _ in range(200)}
    assert any(text.endswith(("three times", "3 times", "thrice")) and ";" not in text for text in unscoped)
    rows = read(tmp_path / "train.jsonl")
    for row in rows:
        assert verify(program_text(row["messages"][2]["content"], "moves"), row["meta"]["plan"]).ok


def test_the_terse_register_appears_only_where_the_config_sets_it_and_every_sample_verifies(tmp_path):
    """config/synth_moves6.yaml words a quarter of the compositional instructions tersely ("up 5,
    north 3, yaw right 40"); config/synth_moves5.yaml, without the setting, never does."""
    terse = re.compile(r"/(?:tc\d|[^/]*\btm\d|[^/]*\btt\d)")
    for name, seed, wanted in (("synth_moves6", 5, True), ("synth_moves5", 5, False)):
        config = SynthConfig.load(ROOT / "config" / f"{name}.yaml", {"plans": 200})
        stats = synthesize(config, tmp_path / name, seed=seed)
        assert stats["verification"]["failed"] == 0
        rows = read(tmp_path / name / "train.jsonl")
        tersely = [row for row in rows if terse.search(row["meta"].get("form", ""))]
        assert bool(tersely) == wanted, name
        for row in tersely:
            assert verify(program_text(row["messages"][2]["content"], "moves"), row["meta"]["plan"]).ok
    said = " ".join(row["messages"][1]["content"].lower() for row in read(tmp_path / "synth_moves6" / "train.jsonl"))
    assert re.search(r"\b(?:up|climb|rise|down|descend|drop) (?:\d+|[a-z]+)(?:[,.]|$)", said)
    assert re.search(r"\b(?:yaw|turn|rotate) (?:left|right) \d+(?:[,.]|$)", said)


def test_wide_distances_are_drawn_only_where_the_config_sets_them_and_every_sample_verifies(tmp_path):
    """config/synth_moves7.yaml gives a quarter of the single moves a half metre, a metre and a half
    or a distance beyond 12 m ("one and a half metres", "twenty metres"); without the setting no
    move leaves distance_m's whole metres."""
    from ro_slm_ros.synthesis.tasks import WIDE_DISTANCES_M

    def distances(config):
        sampler = TaskSampler(config, random.Random(6))
        return {step.distance for _ in range(300) for step in sampler.compositional().steps
                if isinstance(step, Move) and step.angle is None}

    wide = SynthConfig.load(ROOT / "config/synth_moves7.yaml").sampler
    assert distances(wide) & set(WIDE_DISTANCES_M) - set(range(2, 13)) == set(WIDE_DISTANCES_M) - set(range(2, 13))
    assert distances(SynthConfig.load(ROOT / "config/synth_moves6.yaml").sampler) <= set(range(2, 13))
    config = SynthConfig.load(ROOT / "config/synth_moves7.yaml", {"plans": 200})
    _, rows = verified_rows(config, tmp_path, 7)
    said = " ".join(row["messages"][1]["content"].lower() for row in rows)
    assert "and a half" in said and re.search(r"\b(?:thirteen|fourteen|fifteen|sixteen|eighteen|twenty)\b", said)
    assert any("1.5" in row["messages"][2]["content"] for row in rows)


def test_heights_above_home_fly_to_that_height_and_the_checker_reads_them(tmp_path):
    """config/synth_moves8.yaml draws heights above home ("climb to 18 m", "go back to your
    starting altitude"): one aw.fly_to to z = -height or to the start's z, executed to the plan;
    the consistency check reads each such instruction without a height finding."""
    from ro_slm_ros.consistency import check_actions
    from ro_slm_ros.synthesis.tasks import Altitude

    steps = (Move("world", "up", 4, frame_stated=False), Altitude(18, climb=True), Altitude(None, climb=False))
    assert expected_transitions(steps) == [[0.0, 0.0, -4.0, 0.0], [0.0, 0.0, -4.0, 0.0], [0.0, 0.0, 8.0, 0.0]]
    program = compile_program(steps, moves=True)
    assert "aw.fly_to([x, y, -18])" in program and "aw.fly_to([x, y, start[2]])" in program
    assert verify(program, expected_transitions(steps)).ok
    config = SynthConfig.load(ROOT / "config/synth_moves8.yaml", {"plans": 200})
    stats = synthesize(config, tmp_path, seed=8)
    assert stats["verification"]["failed"] == 0
    assert stats["templates"]["forms"].get("altitude", 0) >= 5 and stats["templates"]["forms"].get("altitude-back", 0) >= 3
    rows = read(tmp_path / "train.jsonl")
    heights = [row for row in rows if {"altitude", "altitude-back"} & set(row["meta"].get("forms", ()))]
    for row in heights:
        assert verify(program_text(row["messages"][2]["content"], "moves"), row["meta"]["plan"]).ok
        found = [f for f in check_actions(row["messages"][1]["content"], row["meta"]["plan"]) if f.kind == "height"]
        assert not found, (row["messages"][1]["content"], found)
    assert any("start[2]" in row["messages"][2]["content"] for row in heights)
    older = SynthConfig.load(ROOT / "config/synth_moves7.yaml", {"plans": 200})
    assert "altitude" not in synthesize(older, tmp_path / "older", seed=8)["templates"]["forms"]


def test_bearing_diagonals_and_squares_said_by_their_sense_verify(tmp_path):
    """config/synth_moves8.yaml draws diagonals by bearing ("north-east 10 m", "forward-left 6 m")
    and says half the square families' squares by their own sense and first leg ("clockwise from
    north"); such a square's program lists its legs instead of deriving them from the first square's."""
    from ro_slm_ros.synthesis.tasks import Bearing

    steps = (Turn(to=90.0), Bearing("world", 45, 10), Bearing("body", 315, 4))
    plan = expected_transitions(steps)
    assert [round(v, 3) for v in plan[1][:2]] == [7.071, 7.071]
    assert [round(v, 3) for v in plan[2][:2]] == [2.828, 2.828]  # forward-left while facing east: north-east
    assert verify(compile_program(steps, moves=True), plan).ok
    first = Square(("forward", "right", "backward", "left"), 6)
    second = Square(("left", "backward", "right", "forward"), 6, relation="figure-8", spelled=True)
    assert first.clockwise and not second.clockwise
    program = compile_program((first, second), moves=True)
    assert "legs = [(0, -6), (-6, 0), (0, 6), (6, 0)]" in program and "reversed" not in program
    config = SynthConfig.load(ROOT / "config/synth_moves8.yaml", {"plans": 300})
    stats, rows = verified_rows(config, tmp_path, 9)
    assert stats["templates"]["forms"].get("diagonal-bearing", 0) >= 5
    said = [row["messages"][1]["content"] for row in rows if row["meta"]["family"] not in ("simple", "compositional")]
    assert any(re.search(r"(?:clockwise|anticlockwise) from (?:north|east|south|west)", text) for text in said)
    assert any("north-east" in row["messages"][1]["content"] and "math.radians(45)" in row["messages"][2]["content"]
               for row in rows)


def test_wording_revision_two_mends_the_faults_of_revision_one():
    """Revision 2 keeps a wide distance's half in the N-metre form, drops the bare terse turn that
    reads like a strafe and may give a heading as a three-digit bearing; revision 1 (the earlier
    datasets) keeps its texts."""
    from ro_slm_ros.synthesis.language import Composer

    def said(revision, draw, n=300):
        composer = Composer(random.Random(2), terse_share=1.0, revision=revision)
        composer._terse = True
        return {draw(composer) for _ in range(n)}

    assert said(1, lambda c: c.length_adjective(2.5)) & {"2-meter", "two-metre", "2-metre", "two-meter"}
    assert said(2, lambda c: c.length_adjective(2.5)) == {"2.5-meter", "2.5-metre", "2.5 m", "2.5-m"}
    assert "right 15" in said(1, lambda c: c._terse_turn(Turn(by=15))[0])
    assert "right 15" not in said(2, lambda c: c._terse_turn(Turn(by=15))[0])
    bearings = said(2, lambda c: c.c_turn(Turn(to=90.0, as_heading_number=True))[0])
    assert {"turn to bearing 090", "heading 090"} <= bearings
    assert not any("090" in text for text in said(1, lambda c: c.c_turn(Turn(to=90.0, as_heading_number=True))[0]))
    assert {"a quarter turn left", "an eighth of a turn right"} <= said(2, lambda c: c.c_turn(Turn(by=-90))[0]) | \
        said(2, lambda c: c.c_turn(Turn(by=45))[0])
    pair = Repeat((Move("body", "forward", 4), Turn(by=90)), 4, scoped=True)
    groups = said(2, lambda c: c.c_repeat(pair, None)[0])
    assert any(text.endswith(("; do the pair four times", "; do the pair 4 times")) for text in groups)
    assert any(text.startswith("four rounds of: ") for text in groups)


def test_wording_revision_three_forms_each_appear_and_every_pair_verifies(tmp_path):
    """config/synth_moves9.yaml (wording revision 3) says an absolute turn with its side, returns
    "home", repeats by the figure they make, a heading as a condition, two moves under one verb,
    a final heading first, a spoken correction, "prior to both", a step count and a no-op lead;
    its equal-sided shapes compute their bearings and may start on an intercardinal bearing. Each
    form appears in a small run, every pair verifies, and revision 2 draws none of them."""
    from ro_slm_ros.synthesis.language import Composer
    config = SynthConfig.load(ROOT / "config/synth_moves9.yaml", {"plans": 1500})
    _, rows = verified_rows(config, tmp_path, 5)
    forms = " ".join(row["meta"].get("form", "") for row in rows)
    for form in ("cond0", "cond1", "verb0", "end-first", "correction", "before-both", "count.", "hold."):
        assert form in forms, form
    texts = [row["messages"][1]["content"] for row in rows]
    for pattern in (r"\b(?:yaw|turn) (?:left|right) to\b", r"\b(?:straight|go back|head|fly straight) home\b",
                    r"\bin (?:two|three|four) (?:steps of|\S+ (?:steps|hops))\b", r"degree (?:left|right) turns, \w+ [^;]* after each one",
                    r"No wait|Actually, make that", r"Prior to both|before both of those|which itself comes after",
                    r"\bdiamond\b", r"\ba further \d+|further to the|keep turning", r"half-circle", r"both legs|undo both moves",
                    r"staircase of"):
        assert any(re.search(pattern, text) for text in texts), pattern
    computed = [row for row in rows if "* side)" in row["messages"][2]["content"]]
    assert computed and any("math.radians(45 + 90 * side)" in row["messages"][2]["content"] or
                            "math.radians(45 - 90 * side)" in row["messages"][2]["content"] for row in computed)
    revision3 = Composer(random.Random(3), revision=3)
    for turn, side in ((Turn(to=315.0), r"left|counter|anti"), (Turn(to=60.0, as_heading_number=True), r"right|(?<![-r])clockwise")):
        sided = {revision3.c_turn(turn, yaw=0.0)[0] for _ in range(300)} - {revision3.c_turn(turn)[0] for _ in range(300)}
        assert sided and all(re.search(side, text) for text in sided), sided
    spec = TaskSpec("compositional", "steps-2", (Turn(to=270.0), Move("body", "right", 5)))
    revision2 = Composer(random.Random(3), revision=2)
    said = {revision2.instruction(spec)[0] for _ in range(300)}
    assert not any(re.search(r"once you|with the nose|No wait|turn left to|yaw left to", text) for text in said)


def test_wording_revision_four_forms_each_appear_and_every_pair_verifies(tmp_path):
    """config/synth_moves10.yaml (wording revision 4) flies squares and rectangles without turning
    on the drone's own axes and in the vertical plane, each as one table of legs, and says a
    zig-zag's legs by their compass words; every pair verifies, a vertical shape climbs before it
    descends, and no two steps are said as one where a later step refers back by position."""
    config = SynthConfig.load(ROOT / "config/synth_moves10.yaml", {"plans": 1500})
    _, rows = verified_rows(config, tmp_path, 7)
    plane = [row for row in rows if re.search(r"\b(?:square|rectangle)\.(?:body|vertical)\d", row["meta"].get("form", ""))]
    assert {frame for row in plane for frame in re.findall(r"\.(body|vertical)\d", row["meta"].get("form", ""))} == {"body", "vertical"}
    words = {"body": {(1, 0): "forward", (-1, 0): "back", (0, 1): "right", (0, -1): "left"},
             "vertical": {(1, 0): "forward", (-1, 0): "back", (0, 1): "up", (0, -1): "down"}}
    for row in plane:
        text, code = row["messages"][1]["content"], row["messages"][2]["content"]
        for axis, frame in (("right", "body"), ("up", "vertical")):
            for table in re.findall(rf"for forward, {axis} in \[(.*)\]:", code):
                legs = [(int(a), int(b)) for a, b in re.findall(r"\((-?\d+), (-?\d+)\)", table)]
                said = [words[frame][((a > 0) - (a < 0), (b > 0) - (b < 0))] for a, b in legs]
                assert re.search(r"\b" + r"\b.*?\b".join(said) + r"\b", text), (text, code)
                if frame == "vertical":  # it climbs before it descends, never under its start height
                    heights = [sum(b for _, b in legs[:i + 1]) for i in range(len(legs))]
                    assert min(heights) >= 0, table
    texts = [row["messages"][1]["content"] for row in rows]
    assert any(re.search(r"alternately (?:north|south)-(?:east|west) and|and so on, \w+ legs in all", t) for t in texts)
    forms = [row["meta"].get("form", "") for row in rows]
    merge = re.compile(r"(?:^|[+/(.])(?:cond|verb)\d\(")
    referring = [form for form in forms if re.search(r"(?:^|[+/(])(?:(?:again|ret|retpt|retr)\.|(?:hb|altb)\d)|rep\.again", form)]
    assert referring and not any(merge.search(form) for form in referring)
    assert any(merge.search(form) for form in forms)  # still drawn where nothing refers back
    synthesize(SynthConfig.load(ROOT / "config/synth_moves9.yaml", {"plans": 600}), tmp_path / "r3", seed=6)
    earlier = read(tmp_path / "r3" / "train.jsonl")
    assert not any(re.search(r"\.(?:body|vertical)\d", row["meta"].get("form", "")) or "for forward, up in" in row["messages"][2]["content"]
                   or re.search(r"alternately|and so on, \w+ legs in all|^alternate |, alternate ", row["messages"][1]["content"])
                   for row in earlier)


def test_wording_revision_five_groups_of_up_to_four_steps_with_headings_say_their_count_after_them(tmp_path):
    """config/synth_moves11.yaml repeats groups of up to four steps, compass headings among them
    (each heading other than the group's heading before it); under wording revision 5 a group of
    several steps says its count only after it ("...; do those four steps twice"), and every pair
    verifies. Revision 4 still says some groups count first."""
    config = SynthConfig.load(ROOT / "config/synth_moves11.yaml", {"plans": 600})
    _, rows = verified_rows(config, tmp_path, 8)
    sampler = TaskSampler(config.sampler, random.Random(8))
    shapes = set()
    for _ in range(600):
        group = sampler._repeat()
        shapes.add(tuple("heading" if isinstance(s, Turn) and s.to is not None else "turn" if isinstance(s, Turn)
                         else "move" for s in group.body))
        headings = [s.to for s in group.body if isinstance(s, Turn) and s.to is not None]
        assert all(a != b for a, b in zip(headings, headings[1:])), group
    assert {("heading", "move", "heading", "move"), ("move",) * 4, ("move", "turn", "move")} <= shapes
    texts = [row["messages"][1]["content"] for row in rows]
    assert any(re.search(r"\bthose (?:four|4) steps\b", t) for t in texts)
    from ro_slm_ros.synthesis.language import Composer
    group = Repeat((Turn(to=90.0), Move("body", "forward", 6), Turn(to=0.0), Move("body", "forward", 6)), 2, scoped=True)
    for revision, count_first in ((5, False), (4, True)):
        composer = Composer(random.Random(2), revision=revision)
        said = {composer.c_repeat(group, None)[0] for _ in range(300)}
        first = {t for t in said if re.match(r"(?:repeat |do the following |twice|two |2 )", t)}
        assert bool(first) == count_first, (revision, first)
        assert all(re.search(r"\bthose (?:four|4) steps\b", t) for t in said - first), said


def test_sequences_of_one_and_eight_steps_and_clause_orders_keep_the_flight_order():
    from ro_slm_ros.synthesis.language import Composer
    sampler = TaskSampler(SamplerConfig(composition_steps={8: 1.0}), random.Random(4))
    specs = [sampler.compositional() for _ in range(30)]
    assert all(len(spec.steps) == 8 and "steps-8" in spec.forms for spec in specs)
    sampler = TaskSampler(SamplerConfig(composition_steps={1: 1.0}), random.Random(4))
    assert all(len(sampler.compositional().steps) == 1 for _ in range(30))
    spec = TaskSpec("compositional", "steps-3", (TakeOff(), Move("world", "forward", 7, compass_words=True), Land()))
    composer = Composer(random.Random(0))
    orders = {}
    for _ in range(300):
        text, form, tags = composer.instruction(spec)
        orders[form.split("/")[1].split(".")[0]] = (text, tags)
    assert {"first-last", "last-first", "before-that"} <= set(orders)
    assert all(tags == ("clause-order",) for key, (_, tags) in orders.items()
               if key in ("first-last", "last-first", "before-that", "after", "only-after"))


@pytest.mark.parametrize("profile", ["drone", "rover"])
def test_the_shipped_adapters_datasets_reproduce_from_this_code(profile, tmp_path):
    """models/<adapter>.train.json records the datasets the shipped adapter of ``profile`` was
    trained on; its recipe (`make model`, `make model-rover`) must synthesise the same bytes."""
    missing = [str(path) for path in dev_suite_paths(profile).values() if not path.is_file()]
    if missing:  # decontamination reads every held-out set, so the bytes depend on them
        pytest.skip(f"held-out sets absent here, so the dataset differs: {', '.join(missing)}")
    lora = Path(shipped_models()[profile]["lora"])
    summary = json.loads((ROOT / lora.parent / lora.name.replace(".lora.gguf", ".train.json")).read_text())
    datasets = dict(summary["datasets"])
    # the recipe goes on from a start adapter that the previous recipe built: its datasets too
    start = summary["recipe"]["stages"][0].get("set", {}).get("init_adapter")
    if start:
        record = ROOT / Path(start).with_name(Path(start).name.replace(".lora.gguf", ".train.json"))
        datasets.update(json.loads(record.read_text())["datasets"])
    for name, dataset in datasets.items():
        style = dataset.get("program_style", "blocks")  # recorded since the table style could be chosen
        config = SynthConfig.load(ROOT / dataset["synth_config"], {"plans": dataset["plans"], "program_style": style})
        synthesize(config, tmp_path / name, seed=dataset["seed"])
        for split in ("train", "val"):
            digest = hashlib.sha256((tmp_path / name / f"{split}.jsonl").read_bytes()).hexdigest()
            assert digest == dataset["sha256"][split], (name, split)
