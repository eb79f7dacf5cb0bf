"""The development suite (suites/dev.jsonl): rebuilt by its plan script, well formed, flown exactly by its
references, safe under the default pre-flight, apart from the benchmark's and the operator dev set's wording,
and readable by ``roslm eval``."""
import importlib.util
import json
import math
import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest

from ro_slm_ros.evaluation.suites import BUILT_IN, load_suite
from ro_slm_ros.preflight import SafetyLimits, check_plan, dry_run
from ro_slm_ros.rehearsal import rehearse
from ro_slm_ros.scoring import STRICT, score_flight
from ro_slm_ros.synthesis.decontamination import normalise
from ro_slm_ros.vehicles.kinematic import BENCHMARK_START

ROOT = Path(__file__).resolve().parent.parent
DEV = ROOT / "suites" / "dev.jsonl"
SCRIPT = ROOT / "scripts" / "make_dev_suite.py"
DEVSET = ROOT.parent / "shared" / "devset" / "operator_dev.jsonl"
ROSLM = str(Path(sys.executable).parent / "roslm")
CATEGORIES = ("single", "sequence", "repetition", "return", "order", "frames", "heading", "diagonal", "square",
              "shape", "two-squares")
SHAPES = {"square", "shape", "two-squares"}
ID = re.compile(r"^dev-(?P<category>[a-z-]+)-(?P<number>\d{3})$")


def script():
    spec = importlib.util.spec_from_file_location("make_dev_suite", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up while the class is made
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def tasks():
    name, loaded = load_suite(str(DEV))
    assert name == "dev"
    return loaded


def category(task) -> str:
    return ID.match(task.id)["category"]


def test_the_script_rebuilds_the_committed_file_byte_for_byte():
    assert script().render() == DEV.read_text()
    result = subprocess.run([sys.executable, str(SCRIPT), "--check"], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr


def test_size_categories_ids_and_levels(tasks):
    assert len(tasks) >= 250
    assert all(ID.match(task.id) for task in tasks), [t.id for t in tasks if not ID.match(t.id)]
    assert len({task.id for task in tasks}) == len(tasks)
    assert [int(ID.match(t.id)["number"]) for t in tasks] == list(range(1, len(tasks) + 1))
    counts = Counter(category(task) for task in tasks)
    assert set(counts) == set(CATEGORIES)
    assert min(counts.values()) >= 15, counts
    assert len({task.instruction for task in tasks}) == len(tasks)
    for task in tasks:
        n = len(task.expected)
        want = None if category(task) not in SHAPES and n <= 4 else \
            "Low" if n <= 6 else "Medium" if n <= 10 else "High" if n <= 16 else "Very High"
        assert task.level == want, task.id
        assert all(alt != task.expected for alt in task.alternatives), task.id


def test_every_action_is_a_move_or_a_turn_within_the_limits(tasks):
    for task in tasks:
        for sequence in [task.expected] + task.alternatives:
            x, y, z = BENCHMARK_START.position
            for dx, dy, dz, dyaw in sequence:
                moved = math.hypot(dx, dy, dz)
                assert (moved == 0) != (dyaw == 0), (task.id, "an action moves or turns, never both")
                if dyaw:
                    assert -180 < dyaw <= 180 and abs(dyaw) > STRICT.significant_deg, task.id
                    continue
                assert 1.0 - 1e-6 <= moved <= 20.0 + 1e-6, (task.id, moved)
                x, y, z = x + dx, y + dy, z + dz
                assert 1.0 - 1e-6 <= -z <= 30.0 + 1e-6, (task.id, -z)
                assert math.hypot(x, y) <= 50.0, task.id


def test_every_reference_flies_its_expected_transitions_under_the_strict_rule_and_passes_preflight(tasks):
    for task in tasks:
        flight = rehearse(task.reference)
        assert flight.error is None, (task.id, flight.error)
        score = score_flight(flight, [task.expected], STRICT)
        assert score.success and score.completeness == 1.0, (task.id, flight.call_transitions)
        plan = dry_run(task.reference, BENCHMARK_START)
        check_plan(plan, SafetyLimits())
        assert len(plan.actions) == len(task.expected), task.id
        for flown, expected in zip(plan.actions, task.expected):
            assert all(abs(a - b) <= 0.002 for a, b in zip(flown, expected)), (task.id, flown, expected)


def _plain(text: str) -> list[str]:
    return re.findall(r"[a-z]+|\d+(?:\.\d+)?", text.lower().replace("-", " ").replace("°", " degrees "))


def _grams(words: list[str], n: int = 5) -> set[tuple[str, ...]]:
    return {tuple(words[i:i + n]) for i in range(len(words) - n + 1)}


def _shared_five_grams(ours: list[str], theirs: dict[str, str]) -> list[str]:
    shared = []
    for words in (_plain, normalise):  # as written, and as the synthesiser's decontamination folds it
        index: dict[tuple[str, ...], str] = {}
        for key, text in theirs.items():
            for gram in _grams(words(text)):
                index.setdefault(gram, key)
        for text in ours:
            shared += [f"{text!r} shares {' '.join(g)!r} with {index[g]}" for g in _grams(words(text)) if g in index]
    return shared


def test_no_instruction_shares_a_five_word_sequence_with_the_benchmark_suites(tasks):
    benchmark = {task.id: task.instruction for name in BUILT_IN for task in load_suite(name)[1]}
    assert len(benchmark) == 128
    assert _shared_five_grams([task.instruction for task in tasks], benchmark) == []


def test_no_instruction_shares_a_five_word_sequence_with_the_operator_dev_set(tasks):
    if not DEVSET.is_file():
        pytest.skip(f"{DEVSET} is not present")
    devset = {task.id: task.instruction for task in load_suite(str(DEVSET))[1]}
    assert _shared_five_grams([task.instruction for task in tasks], devset) == []


def test_synthesis_decontaminates_against_the_dev_suite_and_the_operator_dev_set():
    from ro_slm_ros.synthesis.run import held_out_instructions

    sources = held_out_instructions()
    assert len(sources["benchmark"]) == 128
    assert len(sources["dev_suite"]) == len(DEV.read_text().splitlines())
    if DEVSET.is_file():
        assert len(sources["operator_devset"]) == len(DEVSET.read_text().splitlines())


def test_roslm_eval_reads_the_dev_suite_by_path(tmp_path):
    out = tmp_path / "eval"
    result = subprocess.run([ROSLM, "eval", "--suite", str(DEV.relative_to(ROOT)), "--source", "reference",
                             "--out", str(out)], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    suite = json.loads((out / "results.json").read_text())["suites"]["dev"]
    assert suite["n"] == len(DEV.read_text().splitlines())
    assert suite["strict"] == {"sr": 1.0, "completeness": 1.0}
    assert set(suite["by_level"]) == {"Low", "Medium", "High", "Very High"}
