"""Both scoring rules on hand-made traces."""
import pytest

from ro_slm_ros.rehearsal import rehearse
from ro_slm_ros.scoring import REFERENCE, STRICT, score_actions, score_flight

EXPECTED = [[0, 0, 0, 90], [0, 4, 0, 0]]


@pytest.mark.parametrize("trace, ref, strict", [
    ([[0, 0, 0, 90], [0, 4, 0, 0]], (1.0, True), (1.0, True)),
    ([[0, 0, 0, 90], [0, 4, 0, 0], [3, 0, 0, 0]], (1.0, True), (1.0, False)),   # extra action
    ([[0, 0, 0, 90]], (0.5, False), (0.5, False)),                              # missing action
    ([[0, 4, 0, 0], [0, 0, 0, 90]], (0.5, False), (0.5, False)),                # reordered
    ([[0, 0, 0, 90], [1.2, 4, 0, 0]], (1.0, True), (0.0 + 0.5, False)),          # 1.2 m off: reference tolerates
    ([[0, 0, 0, 95], [0, 4, 0, 0]], (1.0, True), (0.0, False)),                 # 5 deg off, then in-order walk stalls
    ([[0, 0, 0, 90], [0, 0, 0, 20], [0, 4, 0, 0]], (1.0, True), (1.0, False)),  # a 20 deg turn: only strict sees it
    ([[0, 0, 0, 90], [0, 1.5, 0, 0], [0, 4, 0, 0]], (1.0, True), (1.0, False)), # a 1.5 m move: only strict sees it
    ([], (0.0, False), (0.0, False)),
])
def test_rules_on_hand_made_traces(trace, ref, strict):
    for rule, (completeness, success) in ((REFERENCE, ref), (STRICT, strict)):
        score = score_actions(trace, EXPECTED, rule)
        assert (score.completeness, score.success) == (pytest.approx(completeness), success), rule.name


def test_reference_rule_segments_by_statement_and_strict_by_skill_call():
    # Two 1.5 m moves in one statement each: reference sees nothing, strict sees two actions.
    flight = rehearse("x, y, z = aw.get_drone_position()\naw.fly_to([x + 1.5, y, z])\naw.fly_to([x + 3, y, z])")
    assert score_flight(flight, [[[3, 0, 0, 0]]], REFERENCE).completeness == 0.0
    strict = score_flight(flight, [[[3, 0, 0, 0]]], STRICT)
    assert strict.actions == [pytest.approx([1.5, 0, 0, 0]), pytest.approx([1.5, 0, 0, 0])]
    assert not strict.success


def test_failed_program_scores_zero_with_its_reason():
    flight = rehearse("aw.set_yaw(90)\nimport os")
    assert "only 'import math'" in str(flight.error)
    assert score_flight(flight, [EXPECTED], REFERENCE).completeness == 0.0
    flight = rehearse("aw.set_yaw(90)\nx = 1 / 0")
    assert "division by zero" in str(flight.error)
    assert score_flight(flight, [EXPECTED], STRICT).completeness == 0.0


def test_alternatives_count_as_correct():
    flight = rehearse("aw.set_yaw(270)")
    assert not score_flight(flight, [[[0, 0, 0, 90]]], STRICT).success
    assert score_flight(flight, [[[0, 0, 0, 90]], [[0, 0, 0, -90]]], STRICT).success
