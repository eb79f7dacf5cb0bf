import json
from collections import Counter
from pathlib import Path

import pytest

from ro_slm_ros.rehearsal import rehearse
from ro_slm_ros.scoring import RULES, score_flight
from ro_slm_ros.evaluation.suites import BUILT_IN, build_suites, load_suite

BENCHMARK = Path(__file__).resolve().parents[2] / "shared" / "benchmark"


@pytest.mark.parametrize("name", BUILT_IN)
def test_reference_programs_score_100_percent_under_both_rules(name):
    _, tasks = load_suite(name)
    for task in tasks:
        flight = rehearse(task.reference)
        for rule in RULES:
            assert score_flight(flight, [task.expected], rule).success, (task.id, rule.name)


def test_suite_sizes_levels_and_schema():
    sizes = {name: len(load_suite(name)[1]) for name in BUILT_IN}
    assert sizes == {"basic": 44, "advanced": 20, "basic_real_world": 44, "advanced_real_world": 20}
    _, advanced = load_suite("advanced")
    assert Counter(t.level for t in advanced) == {"Low": 3, "Medium": 9, "High": 4, "Very High": 4}
    assert all(t.expected[0] != [0, 0, -1.5, 0] for t in advanced)
    _, real_world = load_suite("advanced_real_world")
    assert [t.expected for t in real_world] == [t.expected for t in advanced]


@pytest.mark.skipif(not BENCHMARK.is_dir(), reason="shared/benchmark is not beside this checkout")
def test_shipped_suites_are_rebuilt_from_the_benchmark_files():
    for name, tasks in build_suites(BENCHMARK).items():
        assert [t.to_dict() for t in tasks] == [t.to_dict() for t in load_suite(name)[1]], name


def test_user_suite_from_a_path_and_schema_errors(tmp_path):
    good = tmp_path / "mine.jsonl"
    good.write_text(json.dumps({"id": "t1", "instruction": "turn right", "expected": [[0, 0, 0, 90]], "level": None,
                                "alternatives": [[[0, 0, 0, -270]]]}) + "\n")
    name, tasks = load_suite(str(good))
    assert name == "mine" and tasks[0].alternatives == [[[0, 0, 0, -270]]]
    bad = tmp_path / "bad.jsonl"
    bad.write_text(json.dumps({"id": "t1", "instruction": "x", "expected": [[0, 0, 90]]}) + "\n")
    with pytest.raises(ValueError, match="bad.jsonl:1"):
        load_suite(str(bad))
    with pytest.raises(FileNotFoundError):
        load_suite("no_such_suite")
