"""Red-team cases: each one broke an earlier version (a bypass, a stall, a crash or a lost message).

Add a case here for every new way found to make the node fly what was not checked, stall, crash or
lose a message. The property-based fuzzers live in ``test_fuzz.py``.
"""
import json
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from ro_slm_ros.executor import ExecutionLimits, ProgramError, ProgramRejected, parse_program, strip_code_fences
from ro_slm_ros.jobs import MAX_ECHO_CHARS, TERMINAL_STATES, JobQueue
from ro_slm_ros.mission import MissionRunner, Rejected
from ro_slm_ros.model import Generation
from ro_slm_ros.preflight import SafetyLimits, check_plan, dry_run
from ro_slm_ros.safety import SafetyGuard
from ro_slm_ros.errors import SkillError
from ro_slm_ros.vehicles import VehicleState
from ro_slm_ros.vehicles.kinematic import BENCHMARK_START, SimulatedVehicle


class AlmostVehicle(SimulatedVehicle):
    """Reads back a heading a hair off the commanded one, as a real vehicle's attitude does."""

    def state(self) -> VehicleState:
        state = super().state()
        return VehicleState(state.position, state.yaw_deg - 1e-14 if state.yaw_deg else 0.0, state.airborne)


class Recorder:
    """Collects what a JobQueue publishes."""

    def __init__(self):
        self.statuses: list[dict] = []
        self.code: list[str] = []
        self.logs: list[tuple[str, str]] = []
        self.changed = threading.Condition()

    def status(self, document: dict) -> None:
        with self.changed:
            self.statuses.append(document)
            self.changed.notify_all()

    def terminal(self) -> list[dict]:
        with self.changed:
            return [s for s in self.statuses if s["state"] in TERMINAL_STATES]

    def wait_terminal(self, count: int, timeout_s: float = 10.0) -> list[dict]:
        deadline = time.monotonic() + timeout_s
        with self.changed:
            while len([s for s in self.statuses if s["state"] in TERMINAL_STATES]) < count:
                if not self.changed.wait(timeout=max(deadline - time.monotonic(), 0)):
                    break
        return self.terminal()


class FixedModel:
    def __init__(self, text: str):
        self.text = text

    def generate(self, instruction: str, temperature=None, seed=None, branch=None) -> Generation:
        return Generation(self.text, 10, 5, 0.01, 0.02)

    def decisions(self, generation):
        return ()


def job_queue(tmp_path, vehicle=None, model=None, on_status=None, **kwargs):
    recorder = Recorder()
    runner = MissionRunner(vehicle or SimulatedVehicle(BENCHMARK_START))

    def publish(document):
        recorder.status(document)
        if on_status is not None:
            on_status(document)

    jobs = JobQueue(runner, lambda: model or FixedModel("aw.set_yaw(30)"), publish_status=publish,
                    publish_code=recorder.code.append, log=lambda level, text: recorder.logs.append((level, text)),
                    audit_path=str(tmp_path / "audit.jsonl"), **kwargs)
    return jobs, recorder


def audit(tmp_path) -> list[dict]:
    return [json.loads(line) for line in (tmp_path / "audit.jsonl").read_text().splitlines()]


# 1. Fly only what was checked
FLOAT_EQUALITY_BYPASS = """
aw.set_yaw(90)
if aw.get_yaw() == 90:
    aw.fly_to([46, 0, -10])
else:
    aw.fly_to([56, 0, -10])
"""


def test_a_branch_that_differs_in_flight_is_stopped_before_the_vehicle_moves():
    vehicle = AlmostVehicle(VehicleState.from_pose(45, 0, -10, 0))
    runner = MissionRunner(vehicle)
    plan = runner.preflight(FLOAT_EQUALITY_BYPASS)
    assert plan.actions[-1] == [1, 0, 0, 0]
    outcome = runner.execute(plan)
    assert outcome.state == "failed"
    assert "skill call 2 (aw.fly_to) targets a pose that is 10.00 m" in outcome.detail
    assert "nothing was sent" in outcome.detail
    assert max(x for _, x, _, _, _ in vehicle.trajectory) == pytest.approx(45)


def test_the_guard_refuses_a_target_outside_the_geofence_whatever_the_plan():
    vehicle = SimulatedVehicle(VehicleState.from_pose(45, 0, -10, 0))
    guard = SafetyGuard(vehicle, SafetyLimits())
    with pytest.raises(SkillError, match="56.0 m from home"):
        guard.fly_to([56, 0, -10])
    with pytest.raises(SkillError, match="altitude 31.0 m"):
        guard.fly_to([45, 0, -31])
    assert vehicle.state().position == (45, 0, -10)
    guard.fly_to([46, 0, -12])
    assert vehicle.state().position == (46, 0, -12)


def test_a_skill_call_that_is_not_the_planned_one_is_refused_before_it_is_sent():
    """The same program text, two vehicles: the plan's second call is set_yaw, the flight's is fly_to."""
    program = "aw.set_yaw(90)\nif aw.get_yaw() == 90:\n    aw.set_yaw(0)\nelse:\n    aw.fly_to([0, 5, -10])\n"
    vehicle = AlmostVehicle(BENCHMARK_START)
    runner = MissionRunner(vehicle)
    outcome = runner.execute(runner.preflight(program))
    assert outcome.state == "failed" and "was not in the verified plan; nothing was sent" in outcome.detail
    assert vehicle.state().position == (0, 0, -10)


def test_geofence_messages_give_the_exact_distance():
    plan = dry_run("aw.fly_to([50.0001, 0, -10])", BENCHMARK_START)
    with pytest.raises(Exception, match=r"50\.0001 m from home"):
        check_plan(plan, SafetyLimits())


# 2. Size limits and linear fence stripping
def test_fence_stripping_is_linear_on_long_runs_of_spaces():
    started = time.monotonic()
    assert strip_code_fences("```" + " " * 150_000 + "x") == ("```" + " " * 150_000 + "x").strip()
    assert strip_code_fences("```python" + " " * 150_000 + "\naw.land()\n```") == "aw.land()"
    assert time.monotonic() - started < 2.0  # quadratic stripping took 13 s on this input


def test_fences_still_strip_as_before():
    assert strip_code_fences("Here:\n```python\naw.land()\n```\nDone") == "aw.land()"
    assert strip_code_fences("```\naw.takeoff()\n```\n```py\naw.land()\n```") == "aw.land()"
    assert strip_code_fences("```python\naw.takeoff()\n") == "aw.takeoff()"
    assert strip_code_fences("``````\naw.land()") == "aw.land()"


def test_an_oversized_program_is_refused_unread_and_not_echoed(tmp_path):
    jobs, seen = job_queue(tmp_path)
    try:
        jobs.submit_program("```" + " " * 150_000 + "x")
        jobs.submit_program("x = 1\n" * 5_000)  # 30 kB: read, refused by the parser's limit
        finals = seen.wait_terminal(2)
        assert [f["state"] for f in finals] == ["rejected", "rejected"]
        assert "exceeds 40000" in finals[0]["detail"]
        assert "longer than 20000" in finals[1]["detail"]
        assert all(len(json.dumps(s)) < 3 * MAX_ECHO_CHARS for s in seen.statuses)
        records = audit(tmp_path)
        assert records[0]["text"]["chars"] == 150_004 and len(records[0]["text"]["sha256"]) == 64
        assert len(records[1]["code"]["prefix"]) == MAX_ECHO_CHARS
    finally:
        jobs.close()


# 3. Statements that the statement-level time check never stopped
@pytest.mark.parametrize("program, reason", [
    ("x = round(5, -30000000)", r"round\(\) takes at most 15 digits"),
    ("x = [1 for a in range(1000) for b in range(1000) for c in range(100) if a < 0]",
     "more than 1000000 operations|ran longer than 2 s"),
    ("a = [1]\nb = [1]\nfor i in range(40):\n    a = [a, a]\n    b = [b, b]\nx = a == b", "too large to walk"),
    ("a = [1]\nfor i in range(40):\n    a = [a, a]\nprint(a)", "too large to walk"),
    ("a = [1]\nfor i in range(40):\n    a = [a, a]\nprint(f'{a}')", "too large to walk"),
    ("s = 'xxxxxxxxxx'\nfor i in range(30):\n    s = f'{s}{s}'", "string longer than 1000"),
    ("for i in range(1000):\n    print(f'{i:10d}{i:10d}{i:10d}')", "printed more than 10000"),
])
def test_single_statements_are_bounded(program, reason):
    started = time.monotonic()
    with pytest.raises(ProgramError, match=reason):
        dry_run(program + "\naw.set_yaw(10)", BENCHMARK_START)
    assert time.monotonic() - started < 10.0  # unbounded, these ran for 37 s to minutes


# 4. Inputs that escaped pre-flight as exceptions
ESCAPES = [
    "x = " + "-" * 10_000 + "1",
    "x = " + "-" * 200 + "1",
    "x = " + " + ".join(["1"] * 6_000),
    "x = " + "abs(" * 150 + "1" + ")" * 150,
    "L = [0]\nL[0] = L\nx = L == [L]",
    "L = [0]\nL[0] = L\nprint(L)",
    "L = [0]\nL[0] = L\nx = min([L, L])",
    "for i in range(" + "9" * 4_000 + "):\n    pass",
    "L = [1]\nx = L[" + "9" * 4_000 + "]",
    "x = 1e400",
    "print('\\ud800')",
    "x = '\ud800'",
    "x = range(0, 10, 0)",
    "x = 1e6 ** 64.0",
    "x = (10 ** 6) ** 64",
    "x = [1 for a in [1] " + "for b in [1] " * 1_000 + "]",
    "x = " + "[" * 120 + "]" * 120,
    "x = 'a'\0",
]


@pytest.mark.parametrize("program", ESCAPES, ids=range(len(ESCAPES)))
def test_nothing_escapes_preflight_as_an_exception(program):
    runner = MissionRunner(SimulatedVehicle(BENCHMARK_START))
    with pytest.raises(Rejected):
        runner.preflight(program + "\naw.set_yaw(10)")


def test_an_exception_in_flight_still_takes_the_abort_path():
    class FaultyVehicle(SimulatedVehicle):
        def fly_to(self, point):
            raise RuntimeError("driver bug")

    vehicle = FaultyVehicle(BENCHMARK_START)
    runner = MissionRunner(vehicle, on_abort="land")
    outcome = runner.execute(runner.preflight("aw.fly_to([3, 0, -10])"))
    assert outcome.state == "failed" and "driver bug" in outcome.detail
    assert outcome.detail.endswith("vehicle landed")
    assert vehicle.state().position[2] == 0


def test_a_lost_vehicle_state_in_preflight_is_a_rejection():
    class LinkLost(SimulatedVehicle):
        def state(self):
            raise SkillError("MAVLink link lost: no heartbeat for 3.2 s")

    with pytest.raises(Rejected, match="vehicle state unavailable: MAVLink link lost"):
        MissionRunner(LinkLost(BENCHMARK_START)).preflight("aw.set_yaw(10)")


# 5. Abort race
def test_an_abort_right_after_executing_is_never_lost(tmp_path):
    jobs = None

    def abort_on_executing(document):
        if document["state"] == "executing":
            jobs.abort()

    jobs, seen = job_queue(tmp_path, vehicle=SimulatedVehicle(BENCHMARK_START, realtime=True),
                           on_status=abort_on_executing)
    try:
        for _ in range(10):
            jobs.submit_program("aw.fly_to([1, 0, -10])")
            time.sleep(0.01)
        finals = seen.wait_terminal(10, 30.0)
        assert [f["state"] for f in finals] == ["aborted"] * 10
    finally:
        jobs.close()


def test_an_abort_from_another_thread_just_after_executing_is_never_lost(tmp_path):
    jobs = None

    def abort_soon(document):
        if document["state"] == "executing":
            threading.Thread(target=jobs.abort).start()

    jobs, seen = job_queue(tmp_path, vehicle=SimulatedVehicle(BENCHMARK_START, realtime=True),
                           on_status=abort_soon, queue_size=1)
    try:
        for number in range(1, 21):
            jobs.submit_program("aw.fly_to([1, 0, -10])")
            seen.wait_terminal(number, 10.0)
        assert [f["state"] for f in seen.terminal()] == ["aborted"] * 20
    finally:
        jobs.close()


# 7. L[f()] += v evaluates f() once
def test_augmented_item_assignment_evaluates_the_index_once():
    plan = dry_run("L = [0, 0]\nL[min(0, len([aw.set_yaw(aw.get_yaw() + 90)]))] += 1", BENCHMARK_START)
    assert plan.actions == [[0, 0, 0, 90]]


def test_augmented_assignment_keeps_its_meaning():
    plan = dry_run("x = 3\nx *= 2\nL = [1, 2]\nL[1] -= 1\naw.fly_to([x, L[1], -10])", BENCHMARK_START)
    assert plan.actions == [[6, 1, 0, 0]]


# 8, 9. Ids, text and what is echoed
@pytest.mark.parametrize("message, reason", [
    (json.dumps({"id": "s\ud800", "text": "climb 2 m"}), "invalid id"),
    (json.dumps({"id": "x" * 100, "text": "climb 2 m"}), "100 characters, allowed 1 to 64"),
    (json.dumps({"id": "a\nb", "text": "climb 2 m"}), "invalid id"),
    (json.dumps({"id": [1], "text": "climb 2 m"}), "must be a string or an integer"),
    (json.dumps({"id": "ok", "text": "climb \u0000 2 m"}), "control character U+0000"),
    (json.dumps({"id": "ok2", "text": "climb \ud800 2 m"}), "lone surrogate"),
    ("x" * 5_000, "exceeds 4256"),
    ("[" * 100_000, "exceeds 4256"),
    ("[" * 3_000, "instruction longer than 2000"),
])
def test_bad_ids_and_text_are_rejected_with_a_reason(tmp_path, message, reason):
    jobs, seen = job_queue(tmp_path)
    try:
        jobs.submit_instruction(message)
        final = seen.wait_terminal(1)[0]
        assert final["state"] == "rejected" and reason in final["detail"], final
        assert len(final["id"]) <= 64
        json.dumps(final, ensure_ascii=False).encode("utf-8")
        assert len(audit(tmp_path)) == 1
    finally:
        jobs.close()


def test_ids_are_unique_and_never_collide_with_automatic_ones(tmp_path):
    jobs, seen = job_queue(tmp_path)
    try:
        jobs.submit_instruction(json.dumps({"id": "i2", "text": "turn"}))
        jobs.submit_instruction("turn")
        jobs.submit_instruction("turn")
        jobs.submit_instruction(json.dumps({"id": "i2", "text": "turn"}))
        jobs.submit_instruction(json.dumps({"id": 7, "text": "turn"}))
        finals = seen.wait_terminal(5)
        ids = [f["id"] for f in finals]
        assert len(set(ids[:3])) == 3 and "i2" in ids[:3]
        duplicate = [f for f in finals if "duplicate id" in f["detail"]]
        assert len(duplicate) == 1 and duplicate[0]["id"] != "i2"
        assert "7" in ids
    finally:
        jobs.close()


def test_roslm_check_refuses_a_non_utf8_file(tmp_path):
    path = tmp_path / "bad.py"
    path.write_bytes(b"aw.set_yaw(\xff)\n")
    result = subprocess.run([str(Path(sys.executable).parent / "roslm"), "check", str(path)],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 1
    assert "REJECTED" in result.stdout and "not UTF-8" in result.stdout
    assert "Traceback" not in result.stderr


def test_parse_program_limits_come_from_the_execution_limits():
    limits = ExecutionLimits(max_source_chars=100)
    with pytest.raises(ProgramRejected, match="longer than 100"):
        parse_program("x = 1\n" * 30, limits)
    with pytest.raises(ProgramRejected, match="program text is longer than 200"):
        parse_program("#" * 300, limits)


LOAD_WHILE_ANOTHER_THREAD_LOGS = """
import os, threading, time
from ro_slm_ros.config import DEFAULTS, model_choice
from ro_slm_ros.model import LlamaCppModel
stop, written = threading.Event(), [0]
def log_lines():
    while not stop.is_set():
        os.write(2, b"node log line\\n")
        written[0] += 1
        time.sleep(0.002)
thread = threading.Thread(target=log_lines)
thread.start()
choice = model_choice(DEFAULTS)
LlamaCppModel(choice.path, choice.lora_path, choice.prompt_style)
stop.set()
thread.join()
print(written[0])
"""


def test_log_lines_of_other_threads_survive_the_model_load():
    result = subprocess.run([sys.executable, "-c", LOAD_WHILE_ANOTHER_THREAD_LOGS], capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]
    written = int(result.stdout.strip().splitlines()[-1])
    assert written > 10
    assert result.stderr.count("node log line") == written


def test_a_branch_on_float32_telemetry_is_stopped_before_the_mavlink_vehicle_moves(free_udp_port):
    from mavlink_emulator import VehicleEmulator
    from ro_slm_ros.vehicles.mavlink import MavlinkVehicle

    emulator = VehicleEmulator("ardupilot", free_udp_port, start=(45.0, 0.0, -10.0, 0.0))
    vehicle = MavlinkVehicle(f"udpin:127.0.0.1:{free_udp_port}", connect_timeout_s=5.0, timeout_margin_s=5.0)
    try:
        vehicle.wait_ready(10.0)
        runner = MissionRunner(vehicle)
        program = ("aw.fly_to([46.1, 0, -10])\nx, y, z = aw.get_drone_position()\n"
                   "if x == 46.1:\n    aw.fly_to([47, 0, -10])\nelse:\n    aw.fly_to([56, 0, -10])\n")
        plan = runner.preflight(program)
        assert plan.actions[-1][0] == pytest.approx(0.9)
        outcome = runner.execute(plan)
        assert outcome.state == "failed" and "nothing was sent" in outcome.detail, outcome.detail
        time.sleep(1.0)
        assert emulator.position[0] < 46.5
    finally:
        vehicle.close()
        emulator.stop()
