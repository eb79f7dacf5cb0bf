"""The one rehearsal: what a program does on the shadow vehicle, and how pre-flight reads it."""
import pytest

from ro_slm_ros.executor import ProgramError, ProgramRejected
from ro_slm_ros.preflight import dry_run
from ro_slm_ros.rehearsal import rehearse
from ro_slm_ros.vehicles.kinematic import BENCHMARK_START


def test_transitions_are_recorded_per_statement_and_per_skill_call():
    plan = rehearse("turns = [aw.set_yaw(30), aw.set_yaw(60)]\nfor i in range(2):\n    aw.set_yaw(aw.get_yaw() + 45)")
    assert plan.error is None
    assert plan.statement_transitions == [[0, 0, 0, 60], [0, 0, 0, 45], [0, 0, 0, 45]]
    assert plan.call_transitions == [[0, 0, 0, 30], [0, 0, 0, 30], [0, 0, 0, 45], [0, 0, 0, 45]]
    assert plan.actions == plan.call_transitions


def test_a_failing_program_keeps_what_it_flew_and_pre_flight_raises_its_error():
    plan = rehearse("aw.set_yaw(90)\nx = 1 / 0")
    assert isinstance(plan.error, ProgramError) and "division by zero" in str(plan.error)
    assert plan.call_transitions == [[0, 0, 0, 90]] and plan.statement_transitions == [[0, 0, 0, 90]]
    assert plan.trajectory[-1][4] == 90
    with pytest.raises(ProgramError, match="division by zero"):
        dry_run("aw.set_yaw(90)\nx = 1 / 0", BENCHMARK_START)


def test_a_refused_program_runs_nothing():
    plan = rehearse("import os\naw.set_yaw(90)")
    assert isinstance(plan.error, ProgramRejected)
    assert plan.tree is None and plan.calls == [] and plan.statement_transitions == []
    with pytest.raises(ProgramRejected, match="only 'import math'"):
        dry_run("import os\naw.set_yaw(90)", BENCHMARK_START)
