"""The rover suites (suites/rover_basic.jsonl, rover_advanced.jsonl, rover_dev.jsonl): rebuilt by their plan
script, well formed, driven exactly by their references on the shadow rover, within the rover's limits, and the
dev suite apart from the benchmark suites' wording."""
import importlib.util
import math
import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest

from ro_slm_ros import rover_contract, scoring
from ro_slm_ros.evaluation.suites import BUILT_IN, LEVELS, load_suite
from ro_slm_ros.preflight import check_plan, dry_run
from ro_slm_ros.profiles import ROVER
from ro_slm_ros.rehearsal import rehearse
from ro_slm_ros.safety import RoverSafetyLimits
from ro_slm_ros.vehicles.kinematic import ROVER_START

ROOT = Path(__file__).resolve().parent.parent
SUITES = ROOT / "suites"
SCRIPT = ROOT / "scripts" / "make_rover_suites.py"
NAMES = ("rover_basic", "rover_advanced", "rover_dev")
CATEGORIES = ("single", "sequence", "repetition", "return", "order", "frames", "heading", "diagonal", "square",
              "shape", "detour", "mission")
SHAPES = {"square", "shape"}
IDS = {"rover_basic": re.compile(r"^rover_basic-(?P<number>\d{2})$"),
       "rover_advanced": re.compile(r"^rover_advanced-(?P<number>\d{2})$"),
       "rover_dev": re.compile(r"^rover_dev-(?P<category>[a-z]+)-(?P<number>\d{3})$")}
MINIMUM = {"rover_basic": 40, "rover_advanced": 12, "rover_dev": 110}


def script():
    spec = importlib.util.spec_from_file_location("make_rover_suites", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up while the class is made
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def suites():
    loaded = {}
    for name in NAMES:
        stem, tasks = load_suite(str(SUITES / f"{name}.jsonl"))
        assert stem == name
        loaded[name] = tasks
    return loaded


def all_tasks(suites):
    return [task for name in NAMES for task in suites[name]]


def count_level(n: int) -> str:
    return "Low" if n <= 6 else "Medium" if n <= 10 else "High" if n <= 16 else "Very High"


# ---------------------------------------------------------------- the plan script
def test_the_script_rebuilds_the_committed_files_byte_for_byte():
    rendered = script().render_all()
    assert set(rendered) == set(NAMES)
    for name, text in rendered.items():
        assert text == (SUITES / f"{name}.jsonl").read_text(), name
    result = subprocess.run([sys.executable, str(SCRIPT), "--check"], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr


def test_check_fails_when_a_file_differs_from_a_rebuild(tmp_path):
    for name in NAMES:
        (tmp_path / f"{name}.jsonl").write_text((SUITES / f"{name}.jsonl").read_text())
    with (tmp_path / "rover_dev.jsonl").open("a") as f:
        f.write("\n")
    result = subprocess.run([sys.executable, str(SCRIPT), "--check", "--out-dir", str(tmp_path)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 1 and "rover_dev.jsonl differs" in result.stderr


def test_the_planner_on_hand_computed_examples():
    m = script()
    # at yaw 90 (north) forward is +y and left is -x; turning right from east is negative
    assert m.drive_steps([m.FACE(m.NORTH), m.F(2), m.L(1)]).transitions == \
        [[0.0, 0.0, 0.0, 90.0], [0.0, 2.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0]]
    assert m.drive_steps([m.TR(90), m.R(1.5)]).transitions == [[0.0, 0.0, 0.0, -90.0], [-1.5, 0.0, 0.0, 0.0]]
    # a world move keeps the heading; a two-axis move is one transition; exactly 180 is +180
    assert m.drive_steps([m.N(2), m.BR(m.NE, 2), m.BODY(1, -1)]).transitions == \
        [[0.0, 2.0, 0.0, 0.0], [1.414, 1.414, 0.0, 0.0], [1.0, -1.0, 0.0, 0.0]]
    assert m.drive_steps([m.FACE(m.WEST), m.FACE(m.EAST), m.FACE(m.SOUTH)]).transitions == \
        [[0.0, 0.0, 0.0, 180.0], [0.0, 0.0, 0.0, 180.0], [0.0, 0.0, 0.0, -90.0]]
    # returns: straight home, retrace newest first, back to the start heading, face the way you came
    assert m.drive_steps([m.N(2), m.E(3), m.HOME]).transitions[-1] == [-3.0, -2.0, 0.0, 0.0]
    assert m.drive_steps([m.N(2), m.E(3), m.RETRACE(2)]).transitions[2:] == \
        [[-3.0, 0.0, 0.0, 0.0], [0.0, -2.0, 0.0, 0.0]]
    assert m.drive_steps([m.TL(135), m.HOME_YAW]).transitions[-1] == [0.0, 0.0, 0.0, -135.0]
    assert m.drive_steps([m.N(2), m.FACE_BACK]).transitions[-1] == [0.0, 0.0, 0.0, -90.0]
    # a square nose first: the first leg's turn is skipped (already east), three left turns follow
    square = m.drive_steps(m.poly(m.ring(4, 2, m.EAST), "travel")).transitions
    assert square == [[2.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 90.0], [0.0, 2.0, 0.0, 0.0], [0.0, 0.0, 0.0, 90.0],
                      [-2.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 90.0], [0.0, -2.0, 0.0, 0.0]]
    assert m.reference_program(m.drive_steps([m.FACE(m.SOUTH), m.F(2)])) == \
        "x0, y0, yaw0 = gv.get_pose()\ngv.turn_to(yaw0 - 90)\ngv.move_to(x0, y0 - 2)\n"


@pytest.mark.parametrize("steps, reason", [
    (lambda m: [m.F(4.5)], "outside 0.5-4 m"),
    (lambda m: [m.BODY(2, 0.2)], "outside 0.5-4 m"),
    (lambda m: m.rep(3, m.F(3)), "more than 8 m from the origin"),
    (lambda m: [m.FACE(m.EAST)], "already facing it"),
    (lambda m: [m.TL(30)], "below 45"),
    (lambda m: m.rep(8, m.F(4), m.B(4)), "longer than 60 m"),
    (lambda m: m.rep(16, m.TL(90), m.TR(90)), "32 actions"),
])
def test_the_planner_refuses_tasks_outside_the_rover_limits(steps, reason):
    m = script()
    with pytest.raises(m.TaskError, match=reason):
        m.drive_steps(steps(m))


# ---------------------------------------------------------------- the files
def test_sizes_categories_ids_and_levels(suites):
    for name in NAMES:
        tasks = suites[name]
        assert len(tasks) >= MINIMUM[name], name
        assert all(IDS[name].match(t.id) for t in tasks), [t.id for t in tasks if not IDS[name].match(t.id)]
        first = 1 if name == "rover_dev" else 0
        assert [int(IDS[name].match(t.id)["number"]) for t in tasks] == list(range(first, first + len(tasks)))
        assert len({t.instruction for t in tasks}) == len(tasks), name
        for task in tasks:
            assert task.expected and len(task.expected) <= 30, task.id
            assert all(alt != task.expected for alt in task.alternatives), task.id
    assert len({t.id for t in all_tasks(suites)}) == len(all_tasks(suites))
    for task in suites["rover_basic"]:
        assert task.level is None and 1 <= len(task.expected) <= 2, task.id
    advanced_levels = Counter(task.level for task in suites["rover_advanced"])
    assert set(advanced_levels) == set(LEVELS), advanced_levels
    for task in suites["rover_advanced"]:
        assert task.level == count_level(len(task.expected)), task.id
    counts = Counter(IDS["rover_dev"].match(t.id)["category"] for t in suites["rover_dev"])
    assert set(counts) == set(CATEGORIES) and min(counts.values()) >= 8, counts
    for task in suites["rover_dev"]:
        category = IDS["rover_dev"].match(task.id)["category"]
        want = None if category not in SHAPES and len(task.expected) <= 4 else count_level(len(task.expected))
        assert task.level == want, task.id


def test_every_action_is_a_rover_sized_move_or_turn_within_8_m_of_the_origin(suites):
    for task in all_tasks(suites):
        for sequence in [task.expected] + task.alternatives:
            x, y, path = 0.0, 0.0, 0.0
            assert len(sequence) <= 30, task.id
            for dx, dy, dz, dyaw in sequence:
                assert dz == 0, task.id
                moved = math.hypot(dx, dy)
                assert (moved == 0) != (dyaw == 0), (task.id, "an action moves or turns, never both")
                if dyaw:
                    assert -180 < dyaw <= 180 and abs(dyaw) >= 45, (task.id, dyaw)
                    continue
                assert max(abs(dx), abs(dy)) > 0.3, (task.id, dx, dy)
                x, y, path = x + dx, y + dy, path + moved
                assert math.hypot(x, y) <= 8.0 + 1e-6, (task.id, x, y)
            assert path <= 60.0 + 1e-6, task.id


def test_every_reference_drives_exactly_its_expected_transitions_on_the_shadow_rover(suites):
    for task in all_tasks(suites):
        called = set(re.findall(r"\bgv\.(\w+)\(", task.reference))
        assert called <= set(rover_contract.SKILLS), (task.id, called)
        assert task.reference.startswith("x0, y0, yaw0 = gv.get_pose()\n"), task.id
        plan = rehearse(task.reference, profile=ROVER)
        assert plan.error is None, (task.id, plan.error)
        flown = [call.transition for call in plan.calls if call.name != "get_pose"]
        assert all(any(abs(v) > 1e-9 for v in t) for t in flown), (task.id, "a motion call that does nothing")
        assert len(flown) == len(task.expected), (task.id, flown)
        for got, want in zip(flown, task.expected):
            assert all(abs(a - b) <= 1e-6 for a, b in zip(got, want)), (task.id, got, want)


def test_every_reference_passes_the_rover_preflight(suites):
    for task in all_tasks(suites):
        plan = dry_run(task.reference, ROVER_START, profile=ROVER)
        check_plan(plan, RoverSafetyLimits())
        assert len(plan.actions) == len(task.expected), task.id


def test_every_reference_scores_full_marks_under_the_rover_rules(suites):
    rules = getattr(scoring, "ROVER_RULES", None)
    if rules is None:
        pytest.skip("scoring.ROVER_RULES is not there yet")
    for task in all_tasks(suites):
        plan = rehearse(task.reference, profile=ROVER)
        for rule in rules:
            score = scoring.score_flight(plan, [task.expected] + task.alternatives, rule)
            assert score.success and score.completeness == 1.0, (task.id, rule.name)


# ---------------------------------------------------------------- independence of the wording
def _plain(text: str) -> list[str]:
    return re.findall(r"[a-z]+|\d+(?:\.\d+)?", text.lower().replace("-", " ").replace("°", " degrees "))


def _grams(words: list[str], n: int = 5) -> set[tuple[str, ...]]:
    return {tuple(words[i:i + n]) for i in range(len(words) - n + 1)}


def _shared_five_grams(ours: list[str], theirs: dict[str, str]) -> list[str]:
    index: dict[tuple[str, ...], str] = {}
    for key, text in theirs.items():
        for gram in _grams(_plain(text)):
            index.setdefault(gram, key)
    return [f"{text!r} shares {' '.join(g)!r} with {index[g]}" for text in ours for g in sorted(_grams(_plain(text)))
            if g in index]


def test_the_five_gram_check_finds_a_shared_sequence():
    assert _shared_five_grams(["Then turn-left 90° at once."], {"x": "so turn left 90 degrees at"}) == \
        ["'Then turn-left 90° at once.' shares 'turn left 90 degrees at' with x"]


def test_the_rover_dev_suite_shares_no_five_word_sequence_with_the_rover_benchmark_suites(suites):
    benchmark = {t.id: t.instruction for name in ("rover_basic", "rover_advanced") for t in suites[name]}
    assert _shared_five_grams([t.instruction for t in suites["rover_dev"]], benchmark) == []


def test_the_rover_dev_suite_shares_no_five_word_sequence_with_the_drone_suites(suites):
    drone = {t.id: t.instruction for name in BUILT_IN for t in load_suite(str(SUITES / f"{name}.jsonl"))[1]}
    assert len(drone) == 128
    drone.update({t.id: t.instruction for t in load_suite(str(SUITES / "dev.jsonl"))[1]})
    assert _shared_five_grams([t.instruction for t in suites["rover_dev"]], drone) == []
