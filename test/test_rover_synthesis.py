"""Rover synthesis: every form appears in a small run and verifies on the shadow rover; the geometry
agrees with hand-computed cases; the rows carry the rover's prompt; decontamination covers the
rover suites."""
import json
import random
import re
from pathlib import Path

import pytest

from ro_slm_ros.profiles import ROVER
from ro_slm_ros.prompt import rover_compact_system_prompt
from ro_slm_ros.rehearsal import rehearse
from ro_slm_ros.synthesis import rover
from ro_slm_ros.synthesis.rover import (Course, Detour, Drive, Inspect, Repeat, Return, RoverSpec, Scaled, Shape, Turn,
                                        Waypoints, plan)
from ro_slm_ros.synthesis.run import SynthConfig, dev_suite_paths, synthesize

ROOT = Path(__file__).resolve().parent.parent
FORMS = {"body", "body-diagonal", "world", "world-diagonal", "turn", "heading", "square", "rectangle", "polygon", "retrace", "face-back",
         "zigzag", "course-hold", "course-travel", "figure-8", "repetition", "return", "detour", "sequence", "order"}


def verified_rows(config, out, seed):
    """A synthesis run's train rows, after checking that no pair failed verification and that every
    row's program rehearses on the shadow rover."""
    stats = synthesize(config, out, seed=seed)
    assert stats["verification"]["failed"] == 0
    rows = [json.loads(line) for line in (out / "train.jsonl").read_text().splitlines()]
    for row in rows:
        assert rehearse(row["messages"][2]["content"], profile=ROVER).error is None, row["messages"][2]["content"]
    return rows


@pytest.fixture(scope="module")
def rover_dataset(tmp_path_factory):
    out = tmp_path_factory.mktemp("rover_synth")
    stats = synthesize(SynthConfig(plans=400, profile="rover"), out, seed=3)
    rows = [json.loads(line) for split in ("train", "val") for line in (out / f"{split}.jsonl").read_text().splitlines()]
    return stats, rows


def test_every_rover_form_appears_and_every_program_verifies(rover_dataset):
    stats, rows = rover_dataset
    assert stats["verification"]["failed"] == 0 and stats["verification"]["checked"] >= 400
    assert FORMS <= set(stats["templates"]["forms"]), FORMS - set(stats["templates"]["forms"])
    for row in rows[:300]:
        flight = rehearse(row["messages"][2]["content"], profile=ROVER)
        assert flight.error is None
        moved = [a for a in flight.call_transitions if any(abs(v) > 1e-6 for v in a)]
        assert len(moved) == len(row["meta"]["plan"])
        assert [v for a in moved for v in a] == pytest.approx([v for a in row["meta"]["plan"] for v in a], abs=1e-3)


def test_no_rover_template_covers_more_than_a_small_share(rover_dataset):
    stats, _ = rover_dataset
    assert stats["templates"]["max_template_share"] < 0.02
    assert stats["templates"]["max_clause_template_share"] < 0.05


def test_rover_rows_carry_the_rover_prompt_and_gv_programs(rover_dataset):
    _, rows = rover_dataset
    assert all(row["messages"][0]["content"] == rover_compact_system_prompt() for row in rows)
    assert all("aw." not in row["messages"][2]["content"] and "gv." in row["messages"][2]["content"] for row in rows)


def test_rover_data_is_decontaminated_against_the_rover_suites(rover_dataset):
    stats, _ = rover_dataset
    paths = dev_suite_paths("rover")
    held_out = stats["decontamination"]["held_out_instructions"]
    for name in ("rover_basic", "rover_advanced", "rover_dev"):
        assert paths[name].is_file()
        assert held_out[name] == len(paths[name].read_text().splitlines())
    assert "rover_dev" not in dev_suite_paths("drone")  # the drone's data (and its hash) are unchanged


def test_rover_geometry_by_hand():
    # facing east: forward 2 then slide left 1; turn left 90; forward 1 is then north
    assert plan((Drive("body", 2, 0), Drive("body", 0, 1), Turn(by=90), Drive("body", 1, 0))) == [
        [2.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 90.0], [0.0, 1.0, 0.0, 0.0]]
    # a world move does not depend on the heading; facing south from east is -90
    assert plan((Turn(to="south"), Drive("world", 0, 2))) == [[0.0, 0.0, 0.0, -90.0], [0.0, 2.0, 0.0, 0.0]]
    # a turning square turns after every leg, the last included; a sliding one never turns
    assert len(plan((Shape("square", (1,) * 4, 1),))) == 8
    assert plan((Shape("square", (1,) * 4, -1, slide=True),)) == [
        [1.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]]
    # a travel course skips the turn where the rover already faces the leg
    course = Course("square", rover.course_legs([0, 90, 180, 270], [2] * 4), "travel")
    assert plan((course,))[:2] == [[2.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 90.0]] and len(plan((course,))) == 7
    # a detour by turning ends on the first heading; a return goes straight back
    assert sum(a[3] for a in plan((Detour(1, 1, 3, turns=True),))) == 0
    assert plan((Drive("body", 2, 1), Return()))[-1] == [-2.0, -1.0, 0.0, 0.0]
    assert len(plan((Repeat((Drive("body", 1, 0), Turn(by=-45)), 3),))) == 6


def test_a_program_that_disagrees_with_the_plan_fails_verification():
    spec = RoverSpec("rover-sequence", "simple-2", (Drive("body", 2, 0), Turn(by=90)))
    code, verification = rover.verified_program(spec)
    assert verification.ok
    from ro_slm_ros.synthesis.programs import verify
    assert not verify(code.replace("gv.turn(90)", "gv.turn(-90)"), spec.transitions, profile=ROVER).ok


def test_every_drawn_spec_stays_inside_the_geofence():
    sampler = rover.RoverSampler(rover.RoverSamplerConfig(), random.Random(1))
    for _ in range(300):
        spec = sampler.draw()
        if spec.rejection() is None:
            x = y = 0.0
            for dx, dy, _, _ in spec.transitions:
                x, y = x + dx, y + dy
                assert (x * x + y * y) ** 0.5 <= rover.GEOFENCE_M


def test_rover_wordings_say_only_what_the_plan_does():
    """The wording faults the v3 data fixed stay fixed: "back to the start" / "every move" only for a
    retrace that ends there (its position equal to the start's in the plan), "long sides first" only
    for the longer side, no doubled "then", and a repeated group of several steps only in sentence or
    "Step N:" sequences, where its scope ends with its sentence."""
    rng = random.Random(5)
    sampler, wording = rover.RoverSampler(rover.RoverSamplerConfig(), rng), rover.RoverWording(rng)
    every_move = {text for text, _ in rover.RETRACE_ALL}
    assert not [text for texts in rover.RETRACE.values() for text, _ in texts if text.startswith("then ")]
    seen = {"to_start": 0, "partial": 0, "long first": 0, "short first": 0, "group": 0}
    for _ in range(3000):
        spec = sampler.draw()
        text, form, _ = wording.instruction(spec)
        assert "then then" not in text.lower(), text
        for index, step in enumerate(spec.steps):
            if isinstance(step, rover.Retrace):
                travelled = [sum(axis) for axis in zip(*(action[:2] for action in plan(spec.steps[:index + 1])))]
                assert step.to_start == (step.moves == index), spec
                assert not step.to_start or travelled == pytest.approx([0.0, 0.0], abs=1e-6), spec
                said = {wording.clause(step)[0] for _ in range(40)}
                seen["to_start" if step.to_start else "partial"] += 1
                assert step.to_start or not said & every_move, (spec, said & every_move)
            if isinstance(step, Shape) and step.kind == "rectangle":
                for _ in range(20):
                    shape_text = wording.shape(step)[0]
                    if "sides first" in shape_text:
                        assert ("long sides first" in shape_text) == (step.sides[0] > step.sides[1]), (step, shape_text)
                        seen["long first" if step.sides[0] > step.sides[1] else "short first"] += 1
            if isinstance(step, Repeat) and len(step.steps) > 1 and len(spec.steps) > 1:
                seen["group"] += 1
                assert form.split("/")[1] in ("sentences", "steps"), (form, text)
    assert all(seen.values()), seen


def test_rover_clause_orders_say_when_each_step_happens():
    """The ordering forms that say steps out of flight order: said last step first ("Before that,
    ..."), the first step said last ("Before all that, ..."), or the first and last said before the
    ones between; each is tagged "order", and its text puts the steps where the form says."""
    steps = (Turn(to="north"), Drive("world", 3.0, 0.0), Turn(to="south"))
    wording = rover.RoverWording(random.Random(2))
    seen = set()
    for _ in range(400):
        text, form, tags = wording.instruction(RoverSpec("rover-sequence", "Low", steps))
        order = form.split("/")[1]
        at = {word: text.lower().index(word) for word in ("north", "east", "south")}
        if order == "reversed":
            assert at["south"] < at["east"] < at["north"], text
        elif order == "before-all":
            assert at["east"] < at["south"] < at["north"], text
        elif order == "ends-first":
            assert at["east"] > max(at["north"], at["south"]), text
        else:
            continue
        assert tags == ["order"], (form, tags)
        seen.add(order)
    assert seen == {"reversed", "before-all", "ends-first"}
    two = (Drive("body", 2.0, 0.0), Turn(by=90.0))
    forms = {wording.instruction(RoverSpec("rover-sequence", "Low", two))[1].split("/")[1] for _ in range(300)}
    assert {"before-you", "reversed", "but-first", "before-that", "after-you"} <= forms


MISSION_FORMS = {"sweep", "spiral", "waypoints", "inspect", "scaled"}


def test_rover_missions_appear_only_where_the_config_lists_them_and_every_one_verifies(tmp_path, rover_dataset):
    """config/synth_rover2.yaml draws the mission kinds (lanes, spirals, waypoints, inspection stops,
    a move given as a multiple of the one before); config/synth_rover.yaml, whose datasets the
    shipped adapter was trained on, draws none of them."""
    config = SynthConfig.load(ROOT / "config" / "synth_rover2.yaml", {"plans": 300})
    stats = synthesize(config, tmp_path, seed=5)
    assert stats["verification"]["failed"] == 0 and stats["verification"]["checked"] >= 300
    assert MISSION_FORMS <= set(stats["templates"]["forms"]), MISSION_FORMS - set(stats["templates"]["forms"])
    assert not MISSION_FORMS & set(rover_dataset[0]["templates"]["forms"])
    rows = [json.loads(line) for line in (tmp_path / "train.jsonl").read_text().splitlines()]
    missions = [row for row in rows if "x0 +" in row["messages"][2]["content"] or "that distance" in
                row["messages"][1]["content"] or "lanes" in row["messages"][1]["content"]]
    assert len(missions) >= 20
    for row in missions:
        flight = rehearse(row["messages"][2]["content"], profile=ROVER)
        moved = [a for a in flight.call_transitions if any(abs(v) > 1e-6 for v in a)]
        assert flight.error is None and len(moved) == len(row["meta"]["plan"]), row["messages"][1]["content"]
        assert [v for a in moved for v in a] == pytest.approx([v for a in row["meta"]["plan"] for v in a], abs=1e-3)


def test_rover_mission_geometry_by_hand():
    # three lanes of 2 m east and west, shifting 1 m north, heading held: five world moves
    sweep = Course("sweep", rover.course_legs([0, 90, 180, 90, 0], [2, 1, 2, 1, 2]), "hold")
    assert plan((sweep,)) == [[2.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [-2.0, 0.0, 0.0, 0.0],
                              [0.0, 1.0, 0.0, 0.0], [2.0, 0.0, 0.0, 0.0]]
    # waypoints are given from the start, so each move is the difference from the point before
    assert plan((Drive("body", 1, 0), Waypoints(((2, 1), (4, 3))))) == [
        [1.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [2.0, 2.0, 0.0, 0.0]]
    # an inspection stop turns to look and back; two stops are six actions
    assert plan((Inspect(2, 1.5, -90),)) == [[1.5, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, -90.0], [0.0, 0.0, 0.0, 90.0]] * 2
    # "back up 1 m, turn left 90, then drive forward double that distance": 2 m north
    assert plan((Scaled(Drive("body", -1, 0), Turn(by=90), 2.0),)) == [
        [-1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 90.0], [0.0, 2.0, 0.0, 0.0]]
    # without a turn the multiple goes the same way: slide right 1.5 m, then half as far again
    assert plan((Scaled(Drive("body", 0, -1.5), None, 0.5),))[-1] == [0.0, -0.75, 0.0, 0.0]


def test_rover_wording_revision_two_appears_only_where_the_config_sets_it_and_every_pair_verifies(tmp_path, rover_dataset):
    """config/synth_rover4.yaml: legs under one verb ("go 2 m north, 2 m east"), "N rounds of",
    short heading rules ("heading held", "nose leading"), fractions of a turn, compass moves in
    repeated groups and three laps; the default revision draws none of them."""
    config = SynthConfig.load(ROOT / "config/synth_rover4.yaml", {"plans": 400})
    stats = synthesize(config, tmp_path, seed=4)
    assert stats["verification"]["failed"] == 0
    rows = [json.loads(line) for line in (tmp_path / "train.jsonl").read_text().splitlines()]
    said = " ".join(row["messages"][1]["content"].lower() for row in rows)
    for phrase in ("rounds of:", "heading held", "nose leading", "eighth", "your opening move"):
        assert phrase in said, phrase
    assert any("legs" in row["meta"]["form"] for row in rows)
    assert any("for i in range(3):\n    for " in row["messages"][2]["content"] or
               "for i in range(3):\n    x, y, yaw = gv.get_pose()" in row["messages"][2]["content"] for row in rows)
    for row in rows:
        source = row["messages"][2]["content"]
        flight = rehearse(source, profile=ROVER)
        assert flight.error is None, source
    _, default_rows = rover_dataset
    older = " ".join(row["messages"][1]["content"].lower() for row in default_rows)
    assert "rounds of:" not in older and "nose leading" not in older and "your opening move" not in older


def test_rover_revision_three_forms_by_hand():
    # weaving past two obstacles to the left: out 1 m, past the first, 2 m across, past the second, back
    weave = Detour(1, 1.0, 2.0, obstacles=2)
    assert plan((weave,)) == [[0.0, 1.0, 0.0, 0.0], [2.0, 0.0, 0.0, 0.0], [0.0, -2.0, 0.0, 0.0],
                              [2.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]]
    assert rover.compile_program((weave,)).endswith(
        "gv.move(0, 1)\ngv.move(2, 0)\ngv.move(0, -2)\ngv.move(2, 0)\ngv.move(0, 1)\n")
    # a left-turning 1 m square that looks right 90 degrees and back at every corner, the last one too
    square = Shape("square", (1.0,) * 4, 1, look=-90.0)
    turned = [[0.0, 0.0, 0.0, -90.0], [0.0, 0.0, 0.0, 90.0], [0.0, 0.0, 0.0, 90.0]]
    assert plan((square,)) == [[1.0, 0.0, 0.0, 0.0], *turned, [0.0, 1.0, 0.0, 0.0], *turned,
                               [-1.0, 0.0, 0.0, 0.0], *turned, [0.0, -1.0, 0.0, 0.0], *turned]
    # "come straight back" after a compass move, facing north, is a compass move back (a body
    # move back would go east)
    spec = (Turn(by=90), Drive("world", 0.0, 2.0), rover.Retrace(1))
    assert plan(spec)[-1] == [0.0, -2.0, 0.0, 0.0]
    assert "gv.move_to(x, y - 2)" in rover.compile_program(spec)
    assert rover.verified_program(RoverSpec("rover-sequence", "Low", spec))[1].ok


def test_rover_revision_three_wordings_say_the_sides_they_fly():
    wording = rover.RoverWording(random.Random(0), revision=3)
    for _ in range(40):
        text, _ = wording.detour(Detour(-1, 1.0, 2.0, obstacles=2))  # out to the right first
        assert re.search(r"\bright\b.*\b2 ?(?:m|meters|metres)\b.*?\bleft\b.*\bright\b|"
                         r"\bright\b.*\btwo (?:meters|metres)\b.*?\bleft\b.*\bright\b", text), text
        text, _ = wording.shape(Shape("square", (1.0,) * 4, -1, look=45.0))  # clockwise, looking left
        look = text[re.search(r"and at each corner, before|pausing at each corner|checking \w+ at each corner", text).start():]
        assert re.search(r"look left|left and back|checking left", look) and "right" not in look, text


def test_rover_wording_revision_three_appears_only_where_the_config_sets_it_and_every_pair_verifies(tmp_path):
    """config/synth_rover5.yaml: weaves past two obstacles, looks aside at each corner of a turning
    polygon, retraces of compass moves, a square course on its corner called a diamond; every pair
    verifies, and config/synth_rover4.yaml draws none of them."""
    config = SynthConfig.load(ROOT / "config/synth_rover5.yaml", {"plans": 400})
    rows = verified_rows(config, tmp_path / "r5", 5)
    forms = " ".join(row["meta"]["form"] for row in rows)
    said = " ".join(row["messages"][1]["content"].lower() for row in rows)
    for form in ("dw1", "dw2", "-lk1", "-lk2", "-lk3", "c13", "c14"):
        assert form in forms, form
    assert "diamond" in said and ("weave past them" in said or "slalom round" in said)
    sampler = rover.RoverSampler(config.rover, random.Random(0))
    specs = [sampler.draw() for _ in range(600)]
    back = [spec for spec in specs if any(isinstance(step, rover.Retrace) and isinstance(spec.steps[i - 1], Drive)
                                          and spec.steps[i - 1].frame == "world" for i, step in enumerate(spec.steps) if i)]
    assert back and all(rover.verified_program(spec)[1].ok for spec in back)
    synthesize(SynthConfig.load(ROOT / "config/synth_rover4.yaml", {"plans": 300}), tmp_path / "r4", seed=5)
    older = [json.loads(line) for line in (tmp_path / "r4" / "train.jsonl").read_text().splitlines()]
    assert not any(k in row["meta"]["form"] for row in older for k in ("dw1", "dw2", "-lk", "c13", "c14"))


def test_rover_wording_revision_four_says_again_counts_and_group_counts_after_them(tmp_path):
    """config/synth_rover6.yaml: repeats said as done once and then again a number of times ("...,
    and repeat that twice more": three in all), each in a sentence of its own, and groups of two with
    their count after them ("...; do both twice"); every pair verifies, and config/synth_rover5.yaml
    draws none of them."""
    config = SynthConfig.load(ROOT / "config/synth_rover6.yaml", {"plans": 500})
    rows = verified_rows(config, tmp_path / "r6", 6)
    forms = " ".join(row["meta"]["form"] for row in rows)
    for form in ("ag4[", "ag5[", "ag6[", "ag7[", "rp7[", "rp8["):
        assert form in forms, form
    wording = rover.RoverWording(random.Random(0), revision=4)
    for times, more in ((3, "twice more|two more times"), (4, "three more times")):
        for _ in range(20):
            text, _ = wording.repeat(Repeat((Drive("body", 0.0, 1.0),), times, again=True))
            assert re.search(more, text), text
    for _ in range(20):  # a repeat said with its count after it has a sentence of its own
        text, _, _ = wording.sequence((Turn(by=90), Repeat((Drive("body", 0.0, 1.0),), 3, again=True), Turn(by=-90)))
        repeated = [part for part in re.split(r"(?<=\.) ", text) if "more" in part]
        assert len(repeated) == 1 and not re.search(r"90|quarter", repeated[0]), text
    synthesize(SynthConfig.load(ROOT / "config/synth_rover5.yaml", {"plans": 300}), tmp_path / "r5", seed=6)
    older = " ".join(json.loads(line)["meta"]["form"] for line in (tmp_path / "r5" / "train.jsonl").read_text().splitlines())
    assert not any(form in older for form in ("ag4[", "ag5[", "ag6[", "ag7[", "rp7[", "rp8["))


def test_rover_terse_register_appears_only_where_the_config_sets_it_and_every_pair_verifies(tmp_path):
    """config/synth_rover7.yaml: about 0.3 of the instructions in the terse register (short
    sentences; shapes named first, with their turns, sizes and heading rules as short phrases);
    every pair verifies, and config/synth_rover5.yaml (terse_share 0) draws none of them."""
    config = SynthConfig.load(ROOT / "config/synth_rover7.yaml", {"plans": 400})
    rows = verified_rows(config, tmp_path / "r7", 7)
    terse = [row for row in rows if row["meta"]["form"].split("/")[1].startswith("terse-")]
    assert 0.2 < len(terse) / len(rows) < 0.4
    forms = " ".join(row["meta"]["form"] for row in terse)
    for form in ("terse-sentences/", "terse-commas/", "yp", "ycs", "yrp", "ya2", "yw", "yt", "yz"):
        assert form in forms, form
    synthesize(SynthConfig.load(ROOT / "config/synth_rover5.yaml", {"plans": 300}), tmp_path / "r5", seed=7)
    older = " ".join(json.loads(line)["meta"]["form"] for line in (tmp_path / "r5" / "train.jsonl").read_text().splitlines())
    assert "terse-" not in older


def test_rover_terse_wordings_say_what_the_plan_does():
    """Terse shapes say their sense of turning (and, where they give it, the corner's angle);
    a repeat said "again" has a sentence of its own with the right count; a slide is never a bare
    "left 2", which would read as the turn "left 90"; at terse_share 0 no draw is made."""
    wording = rover.RoverWording(random.Random(0), revision=3, terse_share=1.0)
    clockwise = re.compile(r"(?<!counter-)(?<!anti)clockwise|right")
    for _ in range(40):
        for sense in (1, -1):
            text, form, _ = wording.sequence((Shape("triangle", (2.0, 2.0, 2.0), sense),))
            if form.startswith("terse-"):
                assert bool(clockwise.search(text)) == (sense < 0), text
                assert "degree" not in text or "120" in text, text
        text, form, _ = wording.sequence((Turn(by=90), Repeat((Drive("body", 0.0, 1.0),), 3, again=True)))
        assert form.startswith("terse-sentences/"), text
        repeat = re.split(r"(?<=\.) ", text, maxsplit=1)[1]
        assert re.search(r"(Twice|Two) more|and repeat that twice more|then two more times|do it again, twice more",
                         repeat), text
        text, _ = wording._terse_clause(Drive("body", 0.0, -2.0))
        assert re.match(r"(strafe|slide) right (2|two)", text), text
        text, _ = wording._terse_repeat(Repeat((Shape("square", (2.0,) * 4, 1), Drive("body", 1.0, 0.0)), 2))
        assert text.startswith("Twice: "), text
    plain = rover.RoverWording(random.Random(4), revision=3)
    zero = rover.RoverWording(random.Random(4), revision=3, terse_share=0.0)
    steps = (Drive("body", 2.0, 0.0), Shape("square", (2.0,) * 4, 1), Return())
    spec = RoverSpec("rover-sequence", "Low", steps)
    assert [plain.scenario(spec) for _ in range(5)] == [zero.scenario(spec) for _ in range(5)]
