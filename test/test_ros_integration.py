"""roslm_node and roslm_sim_vehicle as real rclpy nodes talking over real topics and services."""
import json
import math

import pytest
from std_msgs.msg import Empty, String

from ro_slm_ros.composition import LocalGraph


@pytest.fixture
def graph(tmp_path):
    ros = LocalGraph({"audit_log": str(tmp_path / "audit.jsonl")})
    yield ros
    ros.close()


def pose(graph):
    return graph.sim.state().pose


def test_program_flies_the_sim_vehicle_to_the_expected_pose(graph, tmp_path):
    program = "aw.set_yaw(90)\nx, y, z = aw.get_drone_position()\naw.fly_to([x + 2, y, z - 1])\n"
    graph.programs.publish(String(data=program))
    final = graph.wait_terminal(1, 20.0)[0]
    assert graph.states_of(final["id"]) == ["received", "executing", "done"]
    assert final["actions"] == [pytest.approx([0, 0, 0, 90], abs=0.5), pytest.approx([2, 0, -1, 0], abs=0.05)]
    x, y, z, yaw = pose(graph)
    assert (x, y, z, yaw) == pytest.approx((2, 0, -11, 90), abs=0.3)
    assert graph.code and "aw.fly_to" in graph.code[0]
    audit = [json.loads(line) for line in (tmp_path / "audit.jsonl").read_text().splitlines()]
    assert audit[0]["verdict"] == "done" and audit[0]["plan"]["actions"] and audit[0]["executed_actions"]


def test_geofence_breach_is_rejected_and_the_vehicle_never_moves(graph):
    before = pose(graph)
    graph.programs.publish(String(data="aw.fly_to([80, 0, -10])"))
    final = graph.wait_terminal(1, 10.0)[0]
    assert final["state"] == "rejected"
    assert "geofence" in final["detail"]
    assert graph.states_of(final["id"]) == ["received", "rejected"]
    graph.spin_until(lambda: False, 0.5)
    assert pose(graph) == pytest.approx(before, abs=1e-6)
    assert graph.code == []


@pytest.mark.parametrize("program, reason", [
    ("import os\nos.system('true')", "only 'import math'"),
    ("aw.fly_to([0, 0, -10]", "syntax error"),
    ("", "empty program"),
    ("x = 1", "does nothing"),
    ("aw.fly_to([0, 0, -10.5])\nx = 1 / 0", "division by zero"),
])
def test_bad_programs_get_a_clear_rejection_and_the_node_survives(graph, program, reason):
    before = pose(graph)
    graph.programs.publish(String(data=program))
    final = graph.wait_terminal(1, 10.0)[0]
    assert final["state"] == "rejected" and reason in final["detail"]
    assert pose(graph) == pytest.approx(before, abs=1e-6)
    graph.programs.publish(String(data="aw.set_yaw(30)"))
    assert graph.wait_terminal(2, 10.0)[1]["state"] == "done"


def test_abort_stops_the_running_program_and_the_vehicle_holds(graph):
    graph.programs.publish(String(data="aw.fly_to([20, 0, -10])"))
    graph.spin_until(lambda: pose(graph)[0] > 2.0, 10.0)
    graph.aborts.publish(Empty())
    final = graph.wait_terminal(1, 5.0)[0]
    assert final["state"] == "aborted"
    assert "holding" in final["detail"]
    stopped_at = pose(graph)[0]
    graph.spin_until(lambda: False, 1.0)
    assert pose(graph)[0] == pytest.approx(stopped_at, abs=0.25)
    assert stopped_at < 5.0


def test_full_queue_rejects_explicitly_and_every_job_ends_once(tmp_path):
    graph = LocalGraph({"audit_log": "", "queue_size": 1})
    try:
        for _ in range(4):
            graph.programs.publish(String(data="aw.set_yaw(aw.get_yaw() + 30)"))
        finals = graph.wait_terminal(4, 20.0)
        assert sorted(f["state"] for f in finals).count("rejected") >= 1
        assert any("queue full" in f["detail"] for f in finals)
        ids = [f["id"] for f in finals]
        assert len(ids) == len(set(ids)) == 4
    finally:
        graph.close()


def test_instruction_through_the_real_model_flies_the_instruction(graph):
    graph.instructions.publish(String(data=json.dumps({"id": "op-7", "text": "Fly 4 meters up in the world frame."})))
    finals = graph.wait_terminal(1, 90.0)
    assert [f["id"] for f in finals] == ["op-7"]
    states = graph.states_of("op-7")
    assert states == ["received", "generating", "executing", "done"]
    assert finals[0]["actions"] == [pytest.approx([0, 0, -4, 0], abs=0.05)]
    assert finals[0]["timings"]["completion_tokens"] > 0


def test_empty_instruction_is_rejected_without_calling_the_model(graph):
    graph.instructions.publish(String(data="   "))
    final = graph.wait_terminal(1, 5.0)[0]
    assert final["state"] == "rejected" and "empty instruction" in final["detail"]
    assert "generating" not in graph.states_of(final["id"])


# Basic tasks that the shipped fine-tuned model flies correctly in `roslm eval` (results/ro_slm_sft).
FINE_TUNED_BASIC = ("basic-04", "basic-12", "basic-20")


def test_shipped_fine_tuned_model_flies_basic_tasks_end_to_end(graph):
    from ro_slm_ros.evaluation.suites import load_suite
    from ro_slm_ros.scoring import STRICT, score_actions

    def as_if_facing_north(actions, start_yaw_deg):
        """Suite transitions start at yaw 0; the vehicle keeps the heading the previous task left."""
        c, s = math.cos(math.radians(-start_yaw_deg)), math.sin(math.radians(-start_yaw_deg))
        return [[dx * c - dy * s, dx * s + dy * c, dz, dyaw] for dx, dy, dz, dyaw in actions]

    tasks = {task.id: task for task in load_suite("basic")[1]}
    for number, task_id in enumerate(FINE_TUNED_BASIC, start=1):
        task = tasks[task_id]
        start_yaw = pose(graph)[3]
        graph.instructions.publish(String(data=json.dumps({"id": task_id, "text": task.instruction})))
        final = graph.wait_terminal(number, 120.0)[-1]
        assert final["id"] == task_id and final["state"] == "done", final
        flown = as_if_facing_north(final["actions"], start_yaw)
        assert score_actions(flown, task.expected, STRICT).success, (task.instruction, start_yaw, flown)


def test_a_burst_of_100_programs_gets_100_terminal_statuses(tmp_path):
    graph = LocalGraph({"audit_log": str(tmp_path / "audit.jsonl")})
    try:
        for number in range(100):
            graph.programs.publish(String(data=f"aw.set_yaw({number % 7 * 10 + 10})"))
        finals = graph.wait_terminal(100, 60.0)
        assert len(finals) == 100 and len({f["id"] for f in finals}) == 100
        assert {f["state"] for f in finals} <= {"done", "rejected"}
        assert len((tmp_path / "audit.jsonl").read_text().splitlines()) == 100
    finally:
        graph.close()


def test_a_lone_surrogate_id_is_rejected_and_the_node_keeps_working(graph):
    graph.instructions.publish(String(data=json.dumps({"id": "s\ud800", "text": "climb 2 m"})))
    final = graph.wait_terminal(1, 10.0)[0]
    assert final["state"] == "rejected" and "invalid id" in final["detail"]
    graph.programs.publish(String(data="aw.set_yaw(30)"))
    assert graph.wait_terminal(2, 10.0)[1]["state"] == "done"


def test_the_vehicle_readiness_is_published(graph):
    graph.spin_until(lambda: any(s["source"] == "vehicle" for s in graph.statuses), 7.0)
    vehicle = [s for s in graph.statuses if s["source"] == "vehicle"]
    assert vehicle and vehicle[-1]["state"] == "ready" and vehicle[-1]["id"] is None
